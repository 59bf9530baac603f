#!/usr/bin/env python3
"""Can a planner that knows the plant exactly swing each cart-pole variant up?

An independent check of the variants figure's targets (issue 23): a variant that no controller
can solve says nothing about the emotion. For every variant of `models/cartpole.json`'s variants
figure (and the built-in plant), model-predictive control with the cross-entropy method plans on
the closed-form cart-pole equations (RK4, viscous friction on both joints, the rail a hard stop
that keeps the pole's momentum about the pivot, as `harness/plants/src/cartpole_rk4.rs`) with the
variant's parameters, from the hanging pole, for one episode (200 steps of 0.05 s). It knows the
plant exactly and searches 40 steps (2 s) ahead with 4 × 400 samples a step, far more than any
limbic row, so a variant it cannot swing up is beyond the episode's reach, not limbic's.
Reported per variant: the highest cos θ reached and the longest run of cos θ > 0.95 (the task's
`solved` needs 50 steps).

Usage: python3 scripts/variant_feasibility.py [--out docs/figures/variant_feasibility.json]
Needs numpy (scripts/ray.sh's virtual environment has it). Seeded: same numbers every run.
"""
import argparse
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def stepper(p):
    m, h = p["pole_mass"], 0.5 * p["pole_length"]
    big_m = p["cart_mass"] + m
    j = m * p["pole_length"] ** 2 / 12 + m * h * h
    g, bc, bp = p["gravity"], p["cart_damping"], p["pole_damping"]
    force_scale, limit = p["force_scale"], p["rail_limit"]

    def derivative(s, force):
        _, v, theta, omega = s
        sin, cos = np.sin(theta), np.cos(theta)
        a12 = -m * h * cos
        b1 = force - bc * v - m * h * sin * omega * omega
        b2 = m * g * h * sin - bp * omega
        det = big_m * j - a12 * a12
        return np.stack([v, (j * b1 - a12 * b2) / det, omega, (big_m * b2 - a12 * b1) / det])

    def step(s, u, dt, substeps):
        force = np.clip(u, -1.0, 1.0) * force_scale
        d = dt / substeps
        for _ in range(substeps):
            k1 = derivative(s, force)
            k2 = derivative(s + d / 2 * k1, force)
            k3 = derivative(s + d / 2 * k2, force)
            k4 = derivative(s + d * k3, force)
            s = s + d / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            stopping = (np.abs(s[0]) >= limit) & (s[0] * s[1] > 0)
            s[3] = np.where(stopping, s[3] - m * h * np.cos(s[2]) * s[1] / j, s[3])
            s[1] = np.where(stopping, 0.0, s[1])
            s[0] = np.clip(s[0], -limit, limit)
        return s

    return step


def episode(p, steps, dt, horizon=40, population=400, iterations=4, seed=0):
    rng = np.random.default_rng(seed)
    step = stepper(p)
    s = np.array(p["initial_mean"], dtype=float)
    mean = np.zeros(horizon)
    limit = p["rail_limit"]
    best_cos, run, longest = -1.0, 0, 0
    for _ in range(steps):
        std = np.full(horizon, 0.8)
        for _ in range(iterations):
            u = np.clip(mean + std * rng.standard_normal((population, horizon)), -1, 1)
            states = np.repeat(s[:, None], population, axis=1)
            cost = np.zeros(population)
            for k in range(horizon):
                states = step(states, u[:, k], dt, 4)
                cost += -np.cos(states[2]) + 10.0 * (np.abs(states[0]) > 0.95 * limit)
            elite = u[np.argsort(cost)[: population // 10]]
            mean, std = elite.mean(0), elite.std(0) + 0.05
        s = step(s[:, None], np.array([mean[0]]), dt, p["substeps"])[:, 0]
        mean = np.concatenate([mean[1:], [0.0]])
        c = float(np.cos(s[2]))
        best_cos = max(best_cos, c)
        run = run + 1 if c > 0.95 else 0
        longest = max(longest, run)
    return {"max_cos_theta": round(best_cos, 3), "longest_upright_steps": longest}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="write the table as JSON here")
    args = ap.parse_args()
    task = json.load(open(os.path.join(ROOT, "models", "cartpole.json")))
    figure = task["experiments"]["figures"]["variants"]
    cases = [("built-in", {})] + [(v["name"], v["set"]) for v in figure["variants"]]
    rows = []
    for name, patch in cases:
        p = dict(task["plant"], gravity=task["plant"].get("gravity", 9.81))
        p.update({k[len("plant."):]: v for k, v in patch.items() if k.startswith("plant.")})
        result = episode(p, task["episode_steps"], task["control_dt"])
        row = {"variant": name, **result}
        rows.append(row)
        print(json.dumps(row), flush=True)
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            json.dump({"planner": "MPC-CEM on the exact closed-form plant, H = 40, 4 x 400 samples",
                       "rows": rows}, f, indent=1)
        os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
