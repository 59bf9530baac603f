#!/usr/bin/env python3
"""fmpy as the co-simulation master: limbic's controller FMU learns to swing up the rapier
cart-pole of the plant FMU, episode after episode.

    python3 examples/fmpy_cosim.py results/fmu/limbic_cartpole.fmu \
        results/fmu/limbic_cartpole_plant.fmu --episodes 5 --seed 0

Each communication step calls the controller first (it reads the observation and outputs the
action for the coming period) and the plant second. An episode starts with a plant step that has
`reset` set (the plant draws its initial state) and ends with a controller step that has
`episode_end` set (the controller records the last transition and learns). With the same seed
the returns are those of `limbic run --in-process --seed S` on the same task.

`--param NAME=VALUE` sets a controller parameter before initialisation (repeatable), e.g.
`--param learning_mode=1 --param takeover_steps=200` to learn in the background. Each episode's
line gives the longest controller doStep: how long the master was blocked. `--real-time`
paces the loop to the wall clock (one control period per `control_dt` seconds, as a
hardware-in-the-loop master would) and counts the periods that started late.

FMI 2.0 and FMI 3.0 FMUs (`limbic fmu build --fmi 3`) both work: the script reads the model
description's fmiVersion and drives an FMU2Slave or an FMU3Slave; the returns are the same to the
last bit.
"""
import argparse
import json
import shutil
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave


class Fmu:
    """One FMU, unpacked and instantiated, behind the calls this loop needs (FMI 2.0's names
    map to FMI 3.0's: Real is Float64, Integer is Int32, setup and initialisation are one call).
    """

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.fmi3 = self.md.fmiVersion.startswith("3")
        common = dict(
            guid=self.md.guid,  # fmpy's name for FMI 3.0's instantiationToken too
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        if self.fmi3:
            self.slave = FMU3Slave(**common)
        else:
            self.slave = FMU2Slave(**common)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.slave.instantiate()
        self.time = 0.0

    def initialize(self, seed):
        if self.fmi3:
            self.slave.setInt32([self.vr["seed"]], [seed])
            self.slave.enterInitializationMode(startTime=0.0)
        else:
            self.slave.setInteger([self.vr["seed"]], [seed])
            self.slave.setupExperiment(startTime=0.0)
            self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def get_real(self, refs):
        return self.slave.getFloat64(refs) if self.fmi3 else self.slave.getReal(refs)

    def set_real(self, refs, values):
        if self.fmi3:
            self.slave.setFloat64(refs, values)
        else:
            self.slave.setReal(refs, values)

    def set_parameter(self, name, text):
        var = next(v for v in self.md.modelVariables if v.name == name)
        ref = [var.valueReference]
        if var.type in ("Real", "Float64"):
            self.set_real(ref, [float(text)])
        elif var.type in ("Integer", "Int32"):
            if self.fmi3:
                self.slave.setInt32(ref, [int(text)])
            else:
                self.slave.setInteger(ref, [int(text)])
        elif var.type == "Boolean":
            self.slave.setBoolean(ref, [text.lower() in ("1", "true")])
        else:
            raise ValueError(f"{name}: cannot set a {var.type}")

    def get_integer(self, refs):
        return self.slave.getInt32(refs) if self.fmi3 else self.slave.getInteger(refs)

    def names(self, prefix, causality):
        return [
            v.name
            for v in self.md.modelVariables
            if v.name.startswith(prefix) and v.causality == causality
        ]

    def refs(self, names):
        return [self.vr[n] for n in names]

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("controller")
    p.add_argument("plant")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="write the returns here")
    p.add_argument("--real-time", action="store_true",
                   help="pace each control period to control_dt seconds of wall time")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a controller parameter, set before initialisation (repeatable)")
    args = p.parse_args()

    ctrl = Fmu(args.controller, "controller")
    plant = Fmu(args.plant, "plant")
    with open(f"{ctrl.dir}/resources/task.json") as f:
        task = json.load(f)
    h, steps = task["control_dt"], task["episode_steps"]

    obs = ctrl.names("observation.", "input")
    act = ctrl.names("action.", "output")
    assert obs == plant.names("observation.", "output"), "plant and controller disagree"
    c_obs, p_obs = ctrl.refs(obs), plant.refs(obs)
    c_act, p_act = ctrl.refs(act), plant.refs(act)
    end, ret, horizon = ctrl.vr["episode_end"], ctrl.vr["episode_return"], ctrl.vr["horizon_used"]

    for assignment in args.param:
        name, _, value = assignment.partition("=")
        ctrl.set_parameter(name, value)
    for fmu in (ctrl, plant):
        fmu.initialize(args.seed)

    periods, late = 0, 0

    def timed_step():
        nonlocal periods, late
        if args.real_time:
            due = started + periods * h
            now = time.perf_counter()
            if now > due + h:
                late += 1
            else:
                time.sleep(max(0.0, due - now))
        periods += 1
        t = time.perf_counter()
        ctrl.step(h)
        return time.perf_counter() - t

    returns, longest, ends = [], [], []
    started = time.perf_counter()
    for episode in range(args.episodes):
        plant.slave.setBoolean([plant.vr["reset"]], [True])
        plant.step(h)
        plant.slave.setBoolean([plant.vr["reset"]], [False])
        horizons, slowest = 0, 0.0
        for _ in range(steps):
            ctrl.set_real(c_obs, plant.get_real(p_obs))
            ctrl.slave.setBoolean([end], [False])
            slowest = max(slowest, timed_step())
            horizons += ctrl.get_integer([horizon])[0]
            plant.set_real(p_act, ctrl.get_real(c_act))
            plant.step(h)
        ctrl.set_real(c_obs, plant.get_real(p_obs))
        ctrl.slave.setBoolean([end], [True])
        ending = timed_step()  # the controller learns here
        returns.append(ctrl.get_real([ret])[0])
        longest.append(max(slowest, ending))
        ends.append(ending)
        print(
            f"episode {episode + 1:>3}/{args.episodes}  return {returns[-1]:>9.2f}  "
            f"mean horizon {horizons / steps:.2f}  longest doStep {longest[-1] * 1e3:8.2f} ms "
            f"(episode end {ending * 1e3:.2f} ms)",
            flush=True,
        )
    wall = time.perf_counter() - started
    if args.real_time:
        print(f"real time: {late} of {periods} control periods started more than one period late")

    ctrl.close()
    plant.close()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {
                    "seed": args.seed,
                    "returns": [repr(r) for r in returns],
                    "longest_do_step_s": longest,
                    "episode_end_do_step_s": ends,
                    "wall_s": wall,
                    "late_periods": late if args.real_time else None,
                },
                f,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
