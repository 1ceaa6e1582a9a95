#!/usr/bin/env python3
"""Wall pressure against depth in the silo (in.silo), beside Janssen's formula.

    python3 janssen.py silo_wall.dump [janssen.dat] [janssen.png]

silo_wall.dump (dump custom: id mass z, then the 7 columns of the side wall's per-atom array:
number of contacts, the wall's force on the grain, the wall point of the contact) holds frames
of the settled silo after its floor was lowered (friction fully mobilised). Per frame and 10 mm
bin of the contact's height z: the wall pressure p_w = sum of the radial (inward) forces /
(2 pi R dz), and the wall's shear stress tau = sum of the upward forces / (2 pi R dz); both
averaged over the frames. The pile's bulk density rho_b is its mass over the volume of the
cylinder below z = 0.5 H0 .. its mean grain height, and the fill height H = M / (rho_b pi R^2),
so that depth = H - z.

Janssen (1895): the vertical stress sigma_v(d) = (rho_b g D / (4 mu_w K)) (1 - exp(-4 mu_w K d / D)),
the wall pressure p_w = K sigma_v, the wall shear tau = mu_w p_w. The mobilised wall friction mu_w
is measured (sum of tau over sum of p_w); K is fitted (least squares over the bins), and compared
with Jaky's K = 1 - sin(phi) for phi the angle of repose of these grains (25.5 degrees,
../repose, n = 4).

Writes the table (depth, p_w, its standard error, tau, Janssen's p_w with the fitted K, with Jaky's K)
and the plot with matplotlib; if this python has no matplotlib, the script installs Debian's
python3-matplotlib (apt-get, as root or via sudo) and runs itself again with /usr/bin/python3;
if that fails, it writes the table alone.
"""
import math
import os
import shutil
import subprocess
import sys

R = 0.05  # cylinder radius (m), in.silo
G = 9.81
RHO_S = 2500.0
DZ = 0.010
PHI_REPOSE = 25.5  # degrees, (4,3)-like grains n = 4 of ../repose


def frames(path):
    """yield the atom rows of each frame: [(mass, z, ncontacts, fx, fy, fz, px, py, pz)]"""
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[k + 1])
            while not lines[k].startswith("ITEM: ATOMS"):
                k += 1
            cols = lines[k].split()[2:]
            rows = [dict(zip(cols, map(float, lines[k + 1 + j].split()))) for j in range(n)]
            yield rows
            k += 1 + n
        else:
            k += 1


def janssen(d, rho_b, mu, k, diameter):
    lam = diameter / (4.0 * mu * k)
    return k * rho_b * G * lam * (1.0 - math.exp(-d / lam))


def fit_k(depths, pw, rho_b, mu, diameter):
    """least-squares K (golden-section search on [0.01, 3])"""
    def cost(k):
        return sum((janssen(d, rho_b, mu, k, diameter) - p) ** 2 for d, p in zip(depths, pw))
    a, b = 0.01, 3.0
    g = (math.sqrt(5) - 1) / 2
    for _ in range(100):
        c, e = b - g * (b - a), a + g * (b - a)
        if cost(c) < cost(e):
            b = e
        else:
            a = c
    return 0.5 * (a + b)


def install_matplotlib():
    """Debian's python3-matplotlib for /usr/bin/python3 (apt-get, as root or via sudo);
    True if /usr/bin/python3 has it then"""
    system = "/usr/bin/python3"
    if not os.path.exists(system):
        return False

    def has_it():
        return subprocess.run([system, "-c", "import matplotlib"], capture_output=True).returncode == 0

    if not has_it() and shutil.which("apt-get"):
        sudo = [] if os.geteuid() == 0 else ["sudo"]
        print("no matplotlib: apt-get install -y python3-matplotlib", flush=True)
        subprocess.run(sudo + ["apt-get", "install", "-y", "python3-matplotlib"], stdout=subprocess.DEVNULL)
    return has_it()


def pyplot(argv):
    """matplotlib.pyplot, or None; without it, install it and run this script again"""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        if install_matplotlib():
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + argv)
        print("no matplotlib (apt-get install python3-matplotlib): the table only")
        return None


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    plt = pyplot(argv)
    table = argv[2] if len(argv) > 2 else "janssen.dat"
    picture = argv[3] if len(argv) > 3 else "janssen.png"
    per_frame, masses, heights = [], None, []
    sum_normal = sum_shear = 0.0
    for rows in frames(argv[1]):
        bins = {}
        for r in rows:
            if r["f_side[1]"] <= 0:
                continue
            px, py, pz = r["f_side[5]"], r["f_side[6]"], r["f_side[7]"]
            rho = math.hypot(px, py)
            inward = -(r["f_side[2]"] * px + r["f_side[3]"] * py) / rho
            up = r["f_side[4]"]
            b = int(pz // DZ)
            n, s = bins.get(b, (0.0, 0.0))
            bins[b] = (n + inward, s + up)
            sum_normal += inward
            sum_shear += up
        per_frame.append(bins)
        masses = [r["mass"] for r in rows]
        heights.append(sum(r["z"] for r in rows) / len(rows))
    if not per_frame:
        sys.exit("no frames in " + argv[1])
    mass = sum(masses)
    # bulk density from the lower part of the pile: grains with z below the mean grain height
    zmean = sum(heights) / len(heights)
    area = math.pi * R * R
    lower = [r for r in rows if r["z"] < zmean]
    rho_b = sum(r["mass"] for r in lower) / (area * zmean)
    height = mass / (rho_b * area)
    mu = sum_shear / sum_normal
    ring = 2.0 * math.pi * R * DZ
    nb = int(math.ceil(height / DZ))
    depths, pw, err, tau = [], [], [], []
    for b in range(nb):
        samples = [f.get(b, (0.0, 0.0)) for f in per_frame]
        p = [s[0] / ring for s in samples]
        t = [s[1] / ring for s in samples]
        m = sum(p) / len(p)
        sd = math.sqrt(sum((x - m) ** 2 for x in p) / max(len(p) - 1, 1))
        zc = (b + 0.5) * DZ
        if zc > height:
            continue
        depths.append(height - zc)
        pw.append(m)
        err.append(sd / math.sqrt(len(p)))
        tau.append(sum(t) / len(t))
    diameter = 2 * R
    k_fit = fit_k(depths, pw, rho_b, mu, diameter)
    k_jaky = 1.0 - math.sin(math.radians(PHI_REPOSE))
    print(f"{len(per_frame)} frames, {len(masses)} grains, mass {mass:.5g} kg; bulk density "
          f"{rho_b:.1f} kg/m^3 (solid fraction {rho_b / RHO_S:.3f}), fill height {1000 * height:.1f} mm")
    print(f"side wall: normal force {sum_normal / len(per_frame):.4g} N, friction {sum_shear / len(per_frame):.4g} N "
          f"upwards: mobilised friction mu_w = {mu:.3f}")
    print(f"Janssen fit: K = {k_fit:.3f} (Jaky 1 - sin({PHI_REPOSE} deg) = {k_jaky:.3f}); "
          f"saturation length D / (4 mu_w K) = {1000 * diameter / (4 * mu * k_fit):.0f} mm")
    with open(table, "w") as f:
        f.write(f"# silo wall pressure against depth (janssen.py): R = {R} m, rho_b = {rho_b:.1f} kg/m^3, "
                f"H = {height:.4f} m, mu_w = {mu:.4f} (mobilised), K fit = {k_fit:.4f}, K Jaky = {k_jaky:.4f}\n")
        f.write("# depth(m) p_wall(Pa) stderr(Pa) tau_wall(Pa) janssen_fit(Pa) janssen_jaky(Pa)\n")
        for d, p, e, t in zip(depths, pw, err, tau):
            f.write(f"{d:.4f} {p:.3f} {e:.3f} {t:.3f} {janssen(d, rho_b, mu, k_fit, diameter):.3f} "
                    f"{janssen(d, rho_b, mu, k_jaky, diameter):.3f}\n")
    print("table:", table)
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
    dd = [height * j / 100 for j in range(101)]
    ax.errorbar(depths, pw, yerr=err, fmt="o", color="k", label="wall pressure (simulation)")
    ax.plot(depths, tau, "s", color="gray", mfc="none", label="wall shear stress (simulation)")
    ax.plot(dd, [janssen(d, rho_b, mu, k_fit, diameter) for d in dd], "-", color="tab:red",
            label=f"Janssen, fitted K = {k_fit:.2f}, $\\mu_w$ = {mu:.2f}")
    ax.plot(dd, [janssen(d, rho_b, mu, k_jaky, diameter) for d in dd], "--", color="tab:blue",
            label=f"Janssen, Jaky K = 1 - sin {PHI_REPOSE:g}$^\\circ$ = {k_jaky:.2f}")
    ax.plot(dd, [k_fit * rho_b * G * d for d in dd], ":", color="tab:red", label="no wall friction (K fitted)")
    ax.set_xlabel("depth below the fill level (m)")
    ax.set_ylabel("stress on the side wall (Pa)")
    ax.set_title(f"silo R = {1000 * R:.0f} mm, {len(masses)} blocky grains, floor lowered by 1 mm")
    ax.legend(fontsize=8)
    ax.set_xlim(0, height)
    ax.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(picture)
    print("plot:", picture)


if __name__ == "__main__":
    main(sys.argv)
