"""Add an effect from a script: a blast that starts in an empty cavity.

An effect is one registry entry (`sim.core.registry.Effect`): its parameters (default,
unit, range), the dimensions it is defined for, the effects it cannot be combined with
and what it does.  Two kinds:

* an effect that changes the dynamics (a restitution law, spin, a substrate) sets a
  kernel flag, and its branch goes into the kernel template: that is done inside the
  package, not from a script (docs/architecture.md, "How to add an effect");
* a scene-level effect changes only the initial state, through
  ``prepare(scene, initial, rng) -> initial``; it compiles no new kernel, and a script
  can register it (`sim.core.registry.register`).  Its functions are defined at module
  level, since ensembles send the entry to their worker processes with each task.

Here: an explosion in a pre-existing cavity - the background particles within
`radius` diameters of the impulse point are taken out, so the four impulse disks fly
freely before they meet the gas.  The scene names it like any other effect
(``[effects.cavity] radius = 6.0`` in TOML), and its runs are compared with a blast in
the uniform gas, same seeds: the cavity gives the shock a head start, and the blast
forgets it as it sweeps up mass far beyond the cavity's (R(t) converges).  A box of
80 diameters to 300 t_c, packing fraction 0.2, restitution 0.1.  Units: times in
t_c = 1/(v0 n^{1/2}) (n counts the particles left after the cavity), lengths in
diameters.

Run:  python examples/add_an_effect.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import sim
from shockbase.errors import InputError
from shockbase.plotstyle import log_axes, new_figure, save_figure
from sim.core.build import recording
from sim.core.registry import Effect, Param, register


def cavity_prepare(scene, initial, rng):
    """Take the background particles whose centres lie within `radius` of the impulse
    point (minimum image in a periodic box) out of the initial state."""
    a = scene.effects["cavity"]["radius"]
    n_imp = initial.n_impulse
    d = initial.positions - initial.centre
    if scene.boundary != "walls":
        d -= scene.box * np.round(d / scene.box)
    keep = np.sum(d ** 2, axis=1) >= a * a
    keep[:n_imp] = True                     # the impulse particles stay
    initial.info["cavity_removed"] = int(np.sum(~keep))
    return initial.replace(positions=initial.positions[keep],
                           velocities=initial.velocities[keep])


def cavity_check(params, core):
    """The cavity must fit well inside the box (its blast needs room to forget it)."""
    if params["radius"] > core["box"] / 4:
        raise InputError(f"effects.cavity.radius must be <= box / 4 = {core['box'] / 4:g}, "
                         f"got {params['radius']:g}")


CAVITY = Effect(
    name="cavity",
    doc="An empty cavity: the background particles within `radius` of the impulse point "
        "are removed before the blast.",
    params=(Param("radius", 6.0, "diameters", "radius of the empty cavity", lo=0.0,
                  lo_open=True),),
    dims=(2, 3),
    level="scene",                          # only a scene names it: no engine part
    check=cavity_check,
    prepare=cavity_prepare,
    # they hold one value per particle, which removing particles would misalign
    conflicts=("sizes", "ambient", "spin", "impulse_points"),
)


def main(out: Path):
    register(CAVITY, replace=True)          # replace: this script may run twice in one process
    plain = sim.Scene(name="uniform", box=80.0, t_end=300.0, n_samples=13, seeds=(1, 2),
                      observables=("radius", "moving", "energy"))
    cavity = plain.replace(name="cavity", effects={"cavity": {"radius": 6.0}})
    toml = cavity.to_toml()
    print("in its TOML:", toml[toml.index("[effects"):].strip().replace("\n", " "))
    try:
        plain.replace(effects={"cavity": {"radius": 30.0}})
    except InputError as exc:
        print("refused:", exc)

    a_sys, b_sys = sim.build_system(plain, 1), sim.build_system(cavity, 1)
    for name, system in (("uniform", a_sys), ("cavity", b_sys)):
        pos = system.engine.positions().reshape(system.n_particles, -1)
        d = pos - system.centre
        d -= plain.box * np.round(d / plain.box)
        r = np.sqrt(np.sum(d ** 2, axis=1))[system.info["n_impulse"]:]
        print(f"{name}: {system.n_particles} particles, closest background particle "
              f"{r.min():.2f} diameters from the impulse point, removed "
              f"{system.info.get('cavity_removed', 0)}")
    # the kernel modules each scene's run loads: the effect compiled nothing new
    for s in (plain, cavity):
        with recording() as modules:
            sim.run_scene(s, 1)
        print(f"{s.name}: kernel module {', '.join(sorted(set(modules)))}")

    # local worker processes: each task carries the entry (sim.core.registry.shipped)
    ens = {s.name: sim.run_ensemble(s, max_workers=2) for s in (plain, cavity)}
    t = ens["uniform"].t
    print("t [t_c]     R uniform   R cavity   ratio")
    for i in (0, 3, 6, 9, 12):
        ru, rc = ens["uniform"].series["radius"][i], ens["cavity"].series["radius"][i]
        print(f"{t[i]:7.1f}  {ru:10.2f}  {rc:9.2f}  {rc / ru:6.3f}")
    for name, e in ens.items():
        print(f"{name}: moving disks at t_end {e.series['moving'][-1]:.0f}, energy "
              f"{e.series['energy'][-1]:.4f} of {e.series['energy'][0]:.4f} at t = 1 t_c")

    fig, axes = new_figure()
    ax = axes[0, 0]
    for name, e in ens.items():
        ax.errorbar(e.t, e.series["radius"], yerr=e.stderr("radius"), fmt="o-", ms=3,
                    capsize=2, label=name)
    ax.axhline(6.0, color="0.5", ls=":", lw=1)
    log_axes(ax, "xy")
    ax.set_xlabel(r"$t\,/\,t_c$")
    ax.set_ylabel(r"$R$ [diameters]")
    ax.legend(title="2 seeds each")
    print("figure:", save_figure(fig, out / "add_an_effect")["png"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/examples", help="output folder")
    out = Path(parser.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    main(out)
