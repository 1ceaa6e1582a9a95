#!/usr/bin/env python3
"""Tests of granularsuperellipsoidplugin.so against a PLUGIN-enabled lmp.

    plugin_test.py --lmp LMP --plugin-dir DIR --inputs DIR --workdir DIR
                   [--np N --mpiexec='mpirun FLAGS'] CASE

DIR/generated/plugin_styles.txt lists the styles our headers declare ("<kind> <name>"), the
plugin must register exactly those. The cases (exit 1 with the reasons when a check fails):

  exports        the styles library exports only its registration function (no symbol of
                 our classes or the kernel: the host's classes of the same names never bind
                 to ours, nor ours to theirs), the loader only lammpsplugin_init; neither
                 needs a LAMMPS library, and the base classes of our styles are undefined in
                 it (provided by the host, not copied in)
  override       "plugin load" into our lmp: each style is loaded and overrides the built-in
                 one ("Overriding built-in <kind> style <name> from plugin"), "plugin list"
                 lists exactly our styles, no version difference is reported
  bitwise        the pile (in.plugin-pile) run with the built-in styles and with the loaded
                 ones: the dumps of positions, velocities, angular momenta, forces and torques
                 (%.17g) are the same bytes, the contact solver statistics the same line (and
                 there are contacts, forces and torques)
  load-twice     a second "plugin load" of the same file: LAMMPS ignores each style with its
                 message, "plugin list" still has each once, the pile runs
  plugin-path    LAMMPS_PLUGIN_PATH=DIR: LAMMPS loads this one plugin of DIR at start-up
                 (not the styles library or the test loader next to it)
  unload         "plugin unload" of the pair style while in use, then "clear": the input goes
                 on with the built-in style; without "clear" the name is unknown (LAMMPS
                 erases it from its table)
  wrong-version  a loader built for LAMMPS "1 Apr 2026": an ERROR naming both versions, exit
                 status 1 on every rank (no crash), nothing registered
  no-asphere     the plugin in a LAMMPS without ASPHERE: an ERROR naming the missing package
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys

PLUGIN = "granularsuperellipsoidplugin.so"
STYLES = "granularsuperellipsoidplugin-styles.so"    # the styles that need no optional package
ALL_STYLES = "granularsuperellipsoidplugin-styles-all.so"    # all, for a host with OPENMP
WRONG_VERSION = "granularsuperellipsoidplugin-wrongversion.so"
REGISTER = "granularsuperellipsoid_register_styles"
STATS = re.compile(r"^Pair granular/superellipsoid contact solver: (\d+) midway solves, (\d+) contacts.*$",
                   re.M)
# how LAMMPS' override warning names each kind of style
KIND_WORD = {"min": "minimize"}
# the base class constructor every style of a kind calls, which must come from the host
BASE_CLASS = {"pair": "Pair", "bond": "Bond", "angle": "Angle", "dihedral": "Dihedral",
              "improper": "Improper", "kspace": "KSpace", "compute": "Compute", "fix": "Fix",
              "region": "Region", "command": "Command", "run": "Integrate", "min": "Min"}


class Checks:
    def __init__(self):
        self.failures = []

    def require(self, condition, message):
        if not condition:
            self.failures.append(message)
        return condition


class Runner:
    def __init__(self, args):
        self.args = args
        self.count = 0

    def run(self, lines, env=None, lmp=None, np=None):
        """run an input made of lines; returns (exit status, screen output)"""
        self.count += 1
        name = f"run{self.count}"
        path = os.path.join(self.args.workdir, f"in.{name}")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        np = np or self.args.np
        cmd = [lmp or self.args.lmp, "-log", f"log.{name}", "-in", path]
        if np > 1:
            cmd = shlex.split(self.args.mpiexec) + ["-np", str(np)] + cmd
        # no plugins from the caller's LAMMPS_PLUGIN_PATH: each case says what it loads
        full_env = {k: v for k, v in os.environ.items() if k != "LAMMPS_PLUGIN_PATH"}
        full_env.update(env or {})
        proc = subprocess.run(cmd, cwd=self.args.workdir, env=full_env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=600)
        with open(os.path.join(self.args.workdir, f"screen.{name}"), "w") as f:
            f.write(proc.stdout)
        print(f"--- {' '.join(cmd)}: exit status {proc.returncode}")
        return proc.returncode, proc.stdout

    def pile(self, nsteps, dump="pile.dump"):
        return [f"variable nsteps index {nsteps}", f"variable dump index {dump}",
                f"include {os.path.join(self.args.inputs, 'in.plugin-pile')}"]


def expected_styles(plugin_dir):
    with open(os.path.join(plugin_dir, "generated", "plugin_styles.txt")) as f:
        return sorted(tuple(line.split()) for line in f if line.strip())


def listed_styles(output):
    """the styles of the last "plugin list" in output, sorted (LAMMPS lists them in the order
    of registration, kind by kind)"""
    blocks = output.split("Currently loaded plugins:")
    if len(blocks) < 2:
        return None
    return sorted([tuple(m) for m in re.findall(r"^\s*\d+: (\S+) style plugin (\S+)$", blocks[-1], re.M)])


def host_version(output):
    m = re.search(r"^LAMMPS \((.+?)\)$", output, re.M)
    return m.group(1) if m else None


def symbols(path, *flags):
    """(type, demangled name) of each symbol nm lists"""
    out = subprocess.run(["nm", "-C", *flags, path], stdout=subprocess.PIPE, text=True, check=True).stdout
    result = []
    for line in out.splitlines():
        # "<address> <type> <name>", or "<blanks> <type> <name>" for an undefined symbol
        parts = line.split(None, 1) if line.startswith(" ") else line.split(None, 2)[1:]
        if len(parts) == 2:
            result.append((parts[0], parts[1]))
    return result


def needed(path):
    out = subprocess.run(["readelf", "-d", path], stdout=subprocess.PIPE, text=True, check=True).stdout
    return re.findall(r"\(NEEDED\)\s+Shared library: \[(.+)\]", out)


def case_exports(args, runner, checks, styles):
    plugin = os.path.join(args.plugin_dir, PLUGIN)
    exported = [name for _, name in symbols(plugin, "-D", "--defined-only")]
    checks.require(exported == ["lammpsplugin_init"], f"{PLUGIN} exports {exported}, not only lammpsplugin_init")
    checks.require(not any("lammps" in lib for lib in needed(plugin)), f"{plugin} needs a LAMMPS library")
    files = [name for name in (STYLES, ALL_STYLES) if os.path.exists(os.path.join(args.plugin_dir, name))]
    checks.require(STYLES in files, f"no {STYLES}")
    undefined = set()
    for name in files:
        library = os.path.join(args.plugin_dir, name)
        exported = [n for _, n in symbols(library, "-D", "--defined-only")]
        checks.require(REGISTER in exported, f"{name} does not export {REGISTER}")
        # instantiations of the standard library's templates keep its default visibility;
        # they are the same code in host and plugin
        ours = [n for n in exported
                if n != REGISTER and not re.match(r"^(void |bool |\S+\* )?(std|__gnu_cxx)::", n)]
        checks.require(not ours, f"{name} exports symbols other than {REGISTER}: {ours[:10]}")
        libs = needed(library)
        checks.require(not any("lammps" in lib for lib in libs), f"{library} needs a LAMMPS library: {libs}")
        undefined = {n for _, n in symbols(library, "-D", "--undefined-only")}
        defined = {n for kind, n in symbols(library, "--defined-only")}
        for kind in sorted({kind for kind, _ in styles}):
            base = BASE_CLASS[kind]
            ctor = f"LAMMPS_NS::{base}::{base}(LAMMPS_NS::LAMMPS*"
            checks.require(any(n.startswith(ctor) for n in undefined),
                           f"{name}: {ctor}...) is not taken from the host")
            copied = sorted(n for n in defined if n.startswith(f"LAMMPS_NS::{base}::{base}("))
            checks.require(not copied, f"{name} holds LAMMPS' own {copied}")
    print(f"{PLUGIN} exports lammpsplugin_init, {', '.join(files)} {REGISTER}; "
          f"{len(undefined)} symbols of the last come from the host")


def case_override(args, runner, checks, styles):
    rc, out = runner.run([f"plugin load {os.path.join(args.plugin_dir, PLUGIN)}", "plugin list"])
    checks.require(rc == 0, f"lmp exited with status {rc}")
    for kind, name in styles:
        checks.require(f"Loading plugin: {kind} style {name} " in out, f"no 'Loading plugin' line for {kind} {name}")
        warning = f"WARNING: Overriding built-in {KIND_WORD.get(kind, kind)} style {name} from plugin"
        checks.require(out.count(warning) == 1, f"no (single) '{warning}'")
    checks.require(listed_styles(out) == styles, f"plugin list shows {listed_styles(out)}, not {styles}")
    checks.require("compiled for LAMMPS version" not in out, "LAMMPS reports a version difference")


def case_bitwise(args, runner, checks, styles):
    rc1, builtin = runner.run(runner.pile(2500, "builtin.dump"))
    rc2, loaded = runner.run([f"plugin load {os.path.join(args.plugin_dir, PLUGIN)}"] +
                             runner.pile(2500, "plugin.dump"))
    checks.require(rc1 == 0 and rc2 == 0, f"lmp exited with status {rc1} (built-in), {rc2} (plugin)")
    checks.require("Overriding built-in pair style granular/superellipsoid from plugin" in loaded,
                   "the plugin run did not override the built-in pair style")
    checks.require("Overriding built-in" not in builtin, "the built-in run loaded a plugin")
    stats1, stats2 = STATS.findall(builtin), STATS.findall(loaded)
    checks.require(stats1 and stats1 == stats2, f"contact statistics differ: {stats1} vs {stats2}")
    checks.require(stats1 and int(stats1[-1][1]) > 0, "no contacts in the pile")
    with open(os.path.join(args.workdir, "builtin.dump"), "rb") as f:
        dump1 = f.read()
    with open(os.path.join(args.workdir, "plugin.dump"), "rb") as f:
        dump2 = f.read()
    checks.require(dump1 == dump2, "the dumps differ (builtin.dump, plugin.dump)")
    rows = [line.split() for line in dump1.decode().split("ITEM: ATOMS")[1].splitlines()[1:]]
    moving = [r for r in rows if r[1] != "1"]
    forces = max(abs(float(x)) for r in moving for x in r[11:14])
    torques = max(abs(float(x)) for r in moving for x in r[14:17])
    checks.require(len(rows) == 112 and forces > 0 and torques > 0,
                   f"{len(rows)} atoms, largest force {forces}, torque {torques}: not a pile in contact")
    print(f"{len(rows)} atoms, {stats1[-1][1]} contacts, largest force {forces:.6g} N, torque {torques:.6g} N m; "
          f"{len(dump1)} bytes equal")


def case_load_twice(args, runner, checks, styles):
    load = f"plugin load {os.path.join(args.plugin_dir, PLUGIN)}"
    rc, out = runner.run([load, load, "plugin list"] + runner.pile(200))
    checks.require(rc == 0, f"lmp exited with status {rc}")
    for kind, name in styles:
        message = f"Ignoring load of {kind} style {name}: must unload existing {name} plugin first"
        checks.require(out.count(message) == 1, f"no (single) '{message}'")
        warning = f"Overriding built-in {KIND_WORD.get(kind, kind)} style {name} from plugin"
        checks.require(out.count(warning) == 1, f"'{warning}' not printed once")
    checks.require(listed_styles(out) == styles, f"plugin list shows {listed_styles(out)}, not {styles}")
    checks.require(STATS.search(out), "the pile did not run through our pair style")


def case_plugin_path(args, runner, checks, styles):
    rc, out = runner.run(["plugin list"], env={"LAMMPS_PLUGIN_PATH": args.plugin_dir})
    checks.require(rc == 0, f"lmp exited with status {rc}")
    checks.require(f"Loaded 1 plugins from {args.plugin_dir}" in out, f"no 'Loaded 1 plugins from {args.plugin_dir}'")
    checks.require(listed_styles(out) == styles, f"plugin list shows {listed_styles(out)}, not {styles}")


def case_symlink(args, runner, checks, styles):
    """loaded through a link in another folder: the styles are found next to the real file"""
    link = os.path.join(args.workdir, "links", PLUGIN)
    os.makedirs(os.path.dirname(link), exist_ok=True)
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(os.path.join(args.plugin_dir, PLUGIN), link)
    rc, out = runner.run([f"plugin load {link}", "plugin list"])
    checks.require(rc == 0, f"lmp exited with status {rc}")
    checks.require(listed_styles(out) == styles, f"plugin list shows {listed_styles(out)}, not {styles}")


def case_unload(args, runner, checks, styles):
    load = f"plugin load {os.path.join(args.plugin_dir, PLUGIN)}"
    rc, out = runner.run([load] + runner.pile(200, "plugin.dump") +
                         ["plugin unload pair granular/superellipsoid", "plugin list", "clear"] +
                         runner.pile(200, "builtin.dump"))
    checks.require(rc == 0, f"lmp exited with status {rc}")
    checks.require("Unloading pair style granular/superellipsoid" in out, "no 'Unloading' message")
    rest = [s for s in styles if s != ("pair", "granular/superellipsoid")]
    checks.require(listed_styles(out) == rest, f"plugin list after unload shows {listed_styles(out)}")
    checks.require(len(STATS.findall(out)) == 2, "not both runs went through a granular/superellipsoid style")
    rc, out = runner.run([load, "plugin unload pair granular/superellipsoid",
                          "pair_style granular/superellipsoid"])
    checks.require(rc == 1 and "Unrecognized pair style 'granular/superellipsoid'" in out,
                   f"after unload without clear: exit status {rc}, not LAMMPS' 'Unrecognized pair style'")


def case_wrong_version(args, runner, checks, styles):
    rc, out = runner.run([f"plugin load {os.path.join(args.plugin_dir, WRONG_VERSION)}", 'print "loaded"'])
    host = host_version(out)
    message = (f"ERROR: {WRONG_VERSION} was built against the headers of LAMMPS 1 Apr 2026 and cannot "
               f"be loaded into LAMMPS {host}: build it again against the LAMMPS {host} source")
    checks.require(host is not None, "no LAMMPS version banner")
    checks.require(message in out, f"no '{message}'")
    checks.require(rc == 1, f"exit status {rc}, not 1 (LAMMPS' error exit)")
    checks.require("Loading plugin" not in out and "\nloaded\n" not in out, "the input went on after the error")


def case_no_asphere(args, runner, checks, styles):
    proc = subprocess.run([args.lmp, "-h"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    packages = proc.stdout.split("Installed packages:")[-1].split("List of individual style options")[0].split()
    checks.require("ASPHERE" not in packages and "PLUGIN" in packages and "GRANULAR" in packages,
                   f"the host is not PLUGIN and GRANULAR without ASPHERE: {packages}")
    rc, out = runner.run([f"plugin load {os.path.join(args.plugin_dir, PLUGIN)}", 'print "loaded"'])
    message = (f"ERROR: {PLUGIN} needs a LAMMPS with the packages ASPHERE GRANULAR; this one has no ASPHERE "
               "(lmp -h lists its packages")
    checks.require(message in out, f"no '{message}'")
    checks.require(rc == 1, f"exit status {rc}, not 1 (LAMMPS' error exit)")
    checks.require("Loading plugin" not in out and "\nloaded\n" not in out, "the input went on after the error")


CASES = {"exports": case_exports, "override": case_override, "bitwise": case_bitwise,
         "load-twice": case_load_twice, "plugin-path": case_plugin_path, "unload": case_unload,
         "symlink": case_symlink,
         "wrong-version": case_wrong_version, "no-asphere": case_no_asphere}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lmp", required=True)
    p.add_argument("--plugin-dir", required=True)
    p.add_argument("--inputs", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("case", choices=sorted(CASES))
    args = p.parse_args()
    args.plugin_dir = os.path.abspath(args.plugin_dir)
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    checks = Checks()
    CASES[args.case](args, Runner(args), checks, expected_styles(args.plugin_dir))
    if checks.failures:
        print(f"FAILED ({args.case}, outputs in {args.workdir}):")
        for failure in checks.failures:
            print("  " + failure)
        return 1
    print(f"passed: {args.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
