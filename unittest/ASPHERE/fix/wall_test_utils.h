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

// per-atom data by atom ID, spins and wall loads for the wall fix tests

#ifndef LMP_WALL_TEST_UTILS_H
#define LMP_WALL_TEST_UTILS_H

#include "../lammps_session.h"

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"

#include <array>
#include <cmath>
#include <string>

namespace WallTest {

// instances, input lines and the comparison of per-atom vectors as in the other LAMMPS-level
// tests
using LammpsSession::destroy;
using LammpsSession::make_lammps;
using LammpsSession::max_abs;
using LammpsSession::max_diff;
using LammpsSession::PerAtom;
using LammpsSession::run;
using LammpsSession::run_capture;
using LammpsSession::Vec;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::tagint;

// a per-atom vector of the owned atoms by atom ID (x unwrapped); omega of our particles from
// angmom as for spheres (omega = L / (0.4 m r^2))
inline PerAtom gather(LAMMPS *lmp, const std::string &what)
{
    auto *atom = lmp->atom;
    PerAtom out;
    for (int i = 0; i < atom->nlocal; i++) {
        Vec v = {0.0, 0.0, 0.0};
        if (what == "x") {
            double xu[3];
            lmp->domain->unmap(atom->x[i], atom->image[i], xu);
            v = {xu[0], xu[1], xu[2]};
        } else if (what == "spin") {
            if (atom->angmom_flag) {
                const double inertia = 0.4 * atom->rmass[i] * atom->radius[i] * atom->radius[i];
                for (int k = 0; k < 3; k++)
                    v[k] = atom->angmom[i][k] / inertia;
            } else {
                for (int k = 0; k < 3; k++)
                    v[k] = atom->omega[i][k];
            }
        } else {
            double **data = nullptr;
            if (what == "v") data = atom->v;
            if (what == "f") data = atom->f;
            if (what == "torque") data = atom->torque;
            if (what == "angmom") data = atom->angmom;
            for (int k = 0; k < 3; k++)
                v[k] = data[i][k];
        }
        out[atom->tag[i]] = v;
    }
    return out;
}

// spin omega of atom ID t (a few rad/time in varied directions): omega for atom_style
// sphere, angmom = 0.4 m r^2 omega for ours
inline Vec spin_of(tagint t)
{
    return {3.0 * sin(1.3 * t), 2.5 * cos(0.7 * t + 0.4), 2.0 * sin(2.1 * t + 1.0)};
}

inline void set_spins(LAMMPS *lmp, double scale = 1.0)
{
    auto *atom = lmp->atom;
    for (int i = 0; i < atom->nlocal; i++) {
        const Vec w          = spin_of(atom->tag[i]);
        const double r       = atom->radius[i];
        const double inertia = 0.4 * atom->rmass[i] * r * r;
        for (int k = 0; k < 3; k++) {
            if (atom->angmom_flag)
                atom->angmom[i][k] = scale * inertia * w[k];
            else
                atom->omega[i][k] = scale * w[k];
        }
    }
}

// global vector element n (0-based) of fix id
inline double fix_vector(LAMMPS *lmp, const std::string &id, int n)
{
    return lmp->modify->get_fix_by_id(id)->compute_vector(n);
}

} // namespace WallTest

#endif
