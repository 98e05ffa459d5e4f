#!/usr/bin/env python3
"""Reduced model on a Timoshenko beam, one thickness effect at a time (docs/jump_cause.md §2d).

An experiment, not part of the suite: it needs usm-reduced built from main with
timoshenko_experiment.patch applied (git apply docs/jump_cause/timoshenko_experiment.patch), which
reads USM_BEAM_THEORY = rotary_inertia | shear | timoshenko and then replaces the stator beam's
harmonic stiffness by that theory's and scales the moment load by K / D at each frequency (normal
contact and the resonance's continuation; not the tangential problem), and USM_SURFACE_OFFSET = poisson, which puts the contact at the top of a
plane-stress strip that thins under bending (w_top = w + nu (h^2/8) w'', first order in (k h)^2).
For each slenderness s (height x s, modulus / s^3, density / s; the beam's rho A and
E I held) and Poisson ratio, the theory's modulus factor is calibrated so that its free frequency at
k equals the Bernoulli-Euler beam's (as the FE strip is calibrated), then the calibrated scene's
normal contact and resonance (its sweep-up jump) are solved. One JSON line per run on stdout.

  timoshenko.py PATCHED_BUILD_BIN SCENE [s ...]
"""
import json
import math
import os
import subprocess
import sys
import tempfile


def omega2(scene, s, factor, theory, nu):
    st = scene["motor"]["stator"]
    E = factor * st["youngs_modulus_pa"] / s**3
    rho, b, h = st["density_kg_m3"] / s, st["width_m"], st["height_m"] * s
    ks, k = st["foundation_n_m2"], 2 * math.pi / scene["motor"]["wavelength_m"]
    A, I = b * h, b * h**3 / 12
    EI, K, J = E * I, 10 * (1 + nu) / (12 + 11 * nu) * E / (2 * (1 + nu)) * A, rho * I
    if theory == "bernoulli_euler":
        return (EI * k**4 + ks) / (rho * A)
    if theory == "rotary_inertia":
        return (EI * k**4 + ks) / (rho * A + J * k * k)
    if theory == "shear":
        return (ks + EI * k**4 * K / (EI * k * k + K)) / (rho * A)
    a, bb, c = rho * A * J, rho * A * (EI * k * k + K) + J * (K * k * k + ks), K * EI * k**4 + ks * (EI * k * k + K)
    return 2 * c / (bb + math.sqrt(bb * bb - 4 * a * c))


def calibrated_factor(scene, s, theory, nu):
    """The factor whose free frequency at k is the Bernoulli-Euler beam's (Newton, 1e-14)."""
    f0 = scene["motor"]["stator"]["modulus_factor"]
    target, f = omega2(scene, s, f0, "bernoulli_euler", nu), f0
    for _ in range(100):
        g = omega2(scene, s, f, theory, nu) - target
        d = (omega2(scene, s, f * (1 + 1e-6), theory, nu) - omega2(scene, s, f, theory, nu)) / (f * 1e-6)
        f -= g / d
        if abs(g) < 1e-14 * target:
            break
    return f


def main():
    bin_dir, scene_file = sys.argv[1], sys.argv[2]
    factors = [float(x) for x in sys.argv[3:]] or [1.0, 0.5, 0.25, 0.125]
    scene = json.load(open(scene_file))
    st = scene["motor"]["stator"]
    for nu in (st["poisson_ratio"], 0.0):
        for s in factors:
            cases = [(t, "none") for t in ("bernoulli_euler", "rotary_inertia", "shear", "timoshenko")]
            if nu != 0:  # the Poisson offset vanishes with nu
                cases += [("bernoulli_euler", "poisson"), ("timoshenko", "poisson")]
            for theory, offset in cases:
                f = st["modulus_factor"] if theory == "bernoulli_euler" else calibrated_factor(scene, s, theory, nu)
                sets = [f"motor.stator.height_m={st['height_m'] * s!r}",
                        f"motor.stator.youngs_modulus_pa={st['youngs_modulus_pa'] / s**3!r}",
                        f"motor.stator.density_kg_m3={st['density_kg_m3'] / s!r}",
                        f"motor.stator.poisson_ratio={nu!r}", f"motor.stator.modulus_factor={f!r}"]
                env = dict(os.environ)
                env.pop("USM_BEAM_THEORY", None)
                if theory != "bernoulli_euler":
                    env["USM_BEAM_THEORY"] = theory
                env.pop("USM_SURFACE_OFFSET", None)
                if offset != "none":
                    env["USM_SURFACE_OFFSET"] = offset
                results, rcs = {}, []
                for study in ("normal_contact", "resonance"):
                    with tempfile.TemporaryDirectory() as out:
                        cmd = [os.path.join(bin_dir, "usm-reduced"), scene_file, "--study", study, "--quiet", "--out", out]
                        for x in sets:
                            cmd += ["--set", x]
                        rc = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
                        rcs.append(rc)
                        results[study] = json.load(open(os.path.join(out, "summary.json"))).get(study, {}) if rc == 0 else {}
                row = {"s": s, "nu": nu, "theory": theory, "surface_offset": offset, "modulus_factor": f, "exit": rcs,
                       "free_frequency_hz": math.sqrt(omega2(scene, s, f, theory, nu)) / (2 * math.pi)}
                row.update({q: results["normal_contact"].get(q) for q in ("alpha", "b_m", "c_m", "moment_amplitude_n")})
                row.update({q: results["resonance"].get(q) for q in ("sweep_up_jump_hz", "sweep_up_end")})
                print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
