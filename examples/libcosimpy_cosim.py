"""The controller FMU learning the cart-pole in a third-party master: libcosim (Open Simulation
Platform) through libcosimpy 0.0.6.

libcosim steps every FMU from the previous communication point's values (Jacobi): over
[t_k, t_k+1] the plant applies the action the controller output at t_k. So the controller runs
with ``action_delay = 1``. Episodes end through libcosim's override manipulator: in the step
after the episode's last, the controller's ``episode_end`` is set (it learns) and the plant's
``reset`` (it starts the next episode); both overrides are released before the next step.

    limbic fmu build --task cartpole --out results/fmu
    python3 examples/libcosimpy_cosim.py results/fmu/limbic_cartpole.fmu \\
        results/fmu/limbic_cartpole_plant.fmu --episodes 5 --seed 0

prints one line per episode: the return (the controller's own ``episode_return``) and the mean
horizon.
"""

import argparse
import sys
import xml.etree.ElementTree as ET
import zipfile

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave


def variables(fmu_path):
    """name -> (value reference, type) from the FMU's modelDescription.xml."""
    with zipfile.ZipFile(fmu_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for v in root.iter("ScalarVariable"):
        ty = next(c.tag for c in v)
        out[v.get("name")] = (int(v.get("valueReference")), ty)
    step = float(root.find("DefaultExperiment").get("stepSize"))
    return out, step


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("controller")
    p.add_argument("plant")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--steps", type=int, default=200, help="control periods per episode")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--method", type=int, default=3, help="0 mf, 1 mb, 2 ilqr, 3 emotion")
    p.add_argument("--horizon", type=int, default=None, help="mb's horizon")
    p.add_argument("--action-delay", type=int, default=1)
    args = p.parse_args(argv)
    log_output_level(CosimLogLevel.ERROR)

    cv, step = variables(args.controller)
    pv, _ = variables(args.plant)
    execution = CosimExecution.from_step_size(step_size=round(step * 1e9))
    ctrl = execution.add_local_slave(CosimLocalSlave(fmu_path=args.controller, instance_name="controller"))
    plant = execution.add_local_slave(CosimLocalSlave(fmu_path=args.plant, instance_name="plant"))
    # The plant's observation feeds the controller's, the controller's action the plant's.
    for name, (vr, ty) in pv.items():
        if name.startswith("observation."):
            execution.connect_real_variables(plant, vr, ctrl, cv[name][0])
    for name, (vr, ty) in cv.items():
        if name.startswith("action."):
            execution.connect_real_variables(ctrl, vr, plant, pv[name][0])
    execution.integer_initial_value(ctrl, cv["seed"][0], args.seed)
    execution.integer_initial_value(ctrl, cv["method"][0], args.method)
    execution.integer_initial_value(ctrl, cv["action_delay"][0], args.action_delay)
    if args.horizon is not None:
        execution.integer_initial_value(ctrl, cv["horizon"][0], args.horizon)
    execution.integer_initial_value(plant, pv["seed"][0], args.seed)

    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)

    end, reset = cv["episode_end"][0], pv["reset"][0]
    ret, horizon = cv["episode_return"][0], cv["horizon_used"][0]
    returns = []
    for e in range(args.episodes):
        h_sum = 0
        for k in range(args.steps):
            execution.step()
            h_sum += observer.last_integer_values(ctrl, [horizon])[0]
        # The episode's last observation: the controller learns, the plant starts the next one;
        # the overrides are released before the next step.
        manipulator.slave_boolean_values(ctrl, [end], [True])
        manipulator.slave_boolean_values(plant, [reset], [True])
        execution.step()
        manipulator.reset_variables(ctrl, CosimVariableType.BOOLEAN, [end])
        manipulator.reset_variables(plant, CosimVariableType.BOOLEAN, [reset])
        r = observer.last_real_values(ctrl, [ret])[0]
        returns.append(r)
        print(f"episode {e + 1:3d}/{args.episodes}  return {r:9.2f}  mean horizon {h_sum / args.steps:.2f}", flush=True)
    return returns


if __name__ == "__main__":
    main()
    sys.exit(0)
