/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   Copyright (2003) Sandia Corporation.  Under the terms of Contract
   DE-AC04-94AL85000 with Sandia Corporation, the U.S. Government retains
   certain rights in this software.  This software is distributed under
   the GNU General Public License.

   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

// What the LAMMPS-level tests share: a LAMMPS instance on MPI_COMM_WORLD, its commands with
// their screen output hidden (shown with -v: the including test defines the global
// `bool verbose`, as LAMMPS' testing/core.h expects), its per-atom vectors by atom ID, and the
// pair style's statistics line.

#ifndef TEST_LAMMPS_SESSION_H
#define TEST_LAMMPS_SESSION_H

#include "atom.h"
#include "compute.h"
#include "domain.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "utils.h"
#include "variable.h"

#include "gtest/gtest.h"

#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <mpi.h>
#include <regex>
#include <string>
#include <vector>

extern bool verbose;

namespace LammpsSession {

using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::tagint;
using Vec = std::array<double, 3>;
using PerAtom = std::map<tagint, Vec>;

inline LAMMPS *make_lammps()
{
    LAMMPS::argv args = {"SuperellipsoidTest", "-log", "none", "-echo", "screen", "-nocite"};
    if (!verbose) ::testing::internal::CaptureStdout();
    auto *lmp = new LAMMPS(args, MPI_COMM_WORLD);
    if (!verbose) ::testing::internal::GetCapturedStdout();
    return lmp;
}

// the commands, their output returned (and printed with -v); a command that throws releases
// the capture first, so that gtest can report the failure
inline std::string run_capture(LAMMPS *lmp, const std::vector<std::string> &lines)
{
    ::testing::internal::CaptureStdout();
    try {
        for (const auto &l : lines)
            lmp->input->one(l);
    } catch (std::exception &e) {
        std::cout << ::testing::internal::GetCapturedStdout();
        throw;
    }
    auto out = ::testing::internal::GetCapturedStdout();
    if (verbose) std::cout << out;
    return out;
}

inline void run(LAMMPS *lmp, const std::vector<std::string> &lines)
{
    run_capture(lmp, lines);
}

inline void destroy(LAMMPS *lmp)
{
    if (!verbose) ::testing::internal::CaptureStdout();
    delete lmp;
    if (!verbose) ::testing::internal::GetCapturedStdout();
}

// a per-atom vector (x unwrapped, v, f, torque, angmom, omega) by atom ID (one process: every
// atom is local)
inline PerAtom gather(LAMMPS *lmp, const std::string &what)
{
    double **data = nullptr;
    auto *atom    = lmp->atom;
    if (what == "x") data = atom->x;
    if (what == "v") data = atom->v;
    if (what == "f") data = atom->f;
    if (what == "torque") data = atom->torque;
    if (what == "angmom") data = atom->angmom;
    if (what == "omega") data = atom->omega;
    EXPECT_NE(data, nullptr) << what;
    PerAtom out;
    if (!data) return out;
    for (int i = 0; i < atom->nlocal; i++) {
        Vec v = {data[i][0], data[i][1], data[i][2]};
        if (what == "x") {
            // unwrapped, so periodic wrapping does not look like a difference
            double xu[3];
            lmp->domain->unmap(atom->x[i], atom->image[i], xu);
            v = {xu[0], xu[1], xu[2]};
        }
        out[atom->tag[i]] = v;
    }
    return out;
}

inline double max_abs(const PerAtom &a)
{
    double m = 0.0;
    for (const auto &p : a)
        for (double c : p.second)
            m = std::max(m, std::fabs(c));
    return m;
}

inline double max_diff(const PerAtom &a, const PerAtom &b)
{
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (const auto &p : a) {
        auto q = b.find(p.first);
        if (q == b.end()) return INFINITY;
        for (int k = 0; k < 3; k++)
            m = std::max(m, std::fabs(p.second[k] - q->second[k]));
    }
    return m;
}

inline double compute_scalar(LAMMPS *lmp, const std::string &id)
{
    auto *c = lmp->modify->get_compute_by_id(id);
    return c->compute_scalar();
}

inline double variable(LAMMPS *lmp, const std::string &name)
{
    char *str    = LAMMPS_NS::utils::strdup("v_" + name);
    double value = lmp->input->variable->compute_equal(str);
    delete[] str;
    return value;
}

// our pair style is in this build (and pair granular, to compare with)
inline bool have_styles(bool need_granular = false)
{
    LAMMPS *lmp = make_lammps();
    bool ok     = LAMMPS_NS::Info(lmp).has_style("pair", "granular/superellipsoid");
    if (need_granular && !LAMMPS_NS::Info(lmp).has_style("pair", "granular")) ok = false;
    destroy(lmp);
    return ok;
}

// the statistics line the pair style prints at the end of a run ("" if none)
inline std::string solver_statistics(const std::string &log)
{
    std::smatch m;
    const std::regex line("Pair granular/superellipsoid contact solver: [^\n]*");
    return std::regex_search(log, m, line) ? m.str() : std::string();
}

} // namespace LammpsSession

#endif
