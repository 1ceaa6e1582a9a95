// clang-format off
/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   Copyright (2003) Sandia Corporation.  Under the terms of Contract
   DE-AC04-94AL85000 with Sandia Corporation, the U.S. Government retains
   certain rights in this software.  This software is distributed under
   the GNU General Public License.

   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */
// clang-format on

/* ----------------------------------------------------------------------
   pair_style granular/superellipsoid with OpenMP threads: each thread takes a
   share of the owned atoms' neighbour lists (so every pair and its history slot
   belongs to one thread), accumulates forces and torques in its ThrData arrays
   (reduced by ThrOMP) and everything else in its own LoopScratch, with its own
   copies of the granular models (they keep state between sub-model calls);
   statistics, warnings and errors are merged after the parallel region.
------------------------------------------------------------------------- */

#include "pair_granular_superellipsoid_omp.h"

#include "atom.h"
#include "comm.h"
#include "gran_sub_mod.h"
#include "granular_model_superellipsoid.h"
#include "neigh_list.h"
#include "suffix.h"

#include "omp_compat.h"

#include <algorithm>

using namespace LAMMPS_NS;
using Granular_NS::GranularModelSuperellipsoid;

/* ---------------------------------------------------------------------- */

PairGranularSuperellipsoidOMP::PairGranularSuperellipsoidOMP(LAMMPS *lmp) :
    PairGranularSuperellipsoid(lmp), ThrOMP(lmp, THR_PAIR), copies_version(-1)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoidOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int nthreads = comm->nthreads;
  thread_models(nthreads);    // before prepare_step(), which sets what changes per step
  prepare_step();

  const int nall = atom->nlocal + atom->nghost;
  const int inum = list->inum;

  // heat flow: thread 0 into the atoms' array, the others into their own
  if (heat_flag) {
    heat.assign(static_cast<size_t>(nall) * (nthreads - 1), 0.0);
    scratch[0].heatflow = atom->heatflow;
    for (int t = 1; t < nthreads; t++)
      scratch[t].heatflow = &heat[static_cast<size_t>(nall) * (t - 1)];
  } else {
    for (auto &s : scratch) s.heatflow = nullptr;
  }

#if defined(_OPENMP)
#pragma omp parallel LMP_DEFAULT_NONE LMP_SHARED(eflag, vflag)
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag, vflag, nall, eatom, vatom, nullptr, thr);
    pair_loop(ifrom, ito, scratch[tid], thr->get_f(), thr->get_torque(), thr);
    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag, vflag, thr);
  }

  if (heat_flag) {
    double *heatflow = atom->heatflow;
    for (int t = 1; t < nthreads; t++) {
      const double *h = &heat[static_cast<size_t>(nall) * (t - 1)];
      for (int i = 0; i < nall; i++) heatflow[i] += h[i];
    }
  }
  finish_step();
}

/* ----------------------------------------------------------------------
   one LoopScratch per thread; thread 0 uses the pair style's models, every
   other thread copies of them, made again after each init: the models set by
   pair_coeff (or read from a restart file) copied once each, the mixed ones
   mixed from the copies of their two sources, as init_one() mixed them
------------------------------------------------------------------------- */

void PairGranularSuperellipsoidOMP::thread_models(int nthreads)
{
  if (static_cast<int>(scratch.size()) == nthreads && copies_version == models_version) return;
  scratch.resize(nthreads);
  copies_version = models_version;
  const int ntypes = atom->ntypes, rows = ntypes + 1;
  scratch[0].models = pair_model;
  for (int t = 1; t < nthreads; t++) {
    LoopScratch &s = scratch[t];
    s.copies.clear();
    s.rows.assign(rows, nullptr);
    s.table.assign(static_cast<size_t>(rows) * rows, nullptr);
    for (int i = 0; i < rows; i++) s.rows[i] = &s.table[static_cast<size_t>(i) * rows];
    s.models = s.rows.data();

    std::vector<GranularModelSuperellipsoid *> copy_of(models.size(), nullptr);
    auto copy = [&](int m) {
      if (!copy_of[m]) {
        s.copies.push_back(std::make_unique<GranularModelSuperellipsoid>(Pair::lmp));
        s.copies.back()->copy_from(*models[m]);
        copy_of[m] = s.copies.back().get();
      }
      return copy_of[m];
    };
    for (int i = 1; i <= ntypes; i++)
      for (int j = i; j <= ntypes; j++) {
        GranularModelSuperellipsoid *m = nullptr;
        if (setflag[i][j]) {
          m = copy(model_index[i][j]);
        } else {
          s.copies.push_back(std::make_unique<GranularModelSuperellipsoid>(Pair::lmp));
          m = s.copies.back().get();
          m->mix_coeffs(copy(model_index[i][i]), copy(model_index[j][j]));
          m->init();
          m->init_superellipsoid();
          const GranularModelSuperellipsoid *original = models[model_index[i][j]].get();
          for (int k = 0; k < Granular_NS::NSUBMODELS; k++)
            m->sub_models[k]->history_index = original->sub_models[k]->history_index;
          m->dt = original->dt;
        }
        s.models[i][j] = s.models[j][i] = m;
      }
  }
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoidOMP::tally(int i, int j, int nlocal, int newton_pair,
                                          const double *fi, const double *del, void *thr)
{
  ev_tally_xyz_thr(this, i, j, nlocal, newton_pair, 0.0, 0.0, fi[0], fi[1], fi[2], del[0], del[1],
                   del[2], static_cast<ThrData *>(thr));
}

/* ---------------------------------------------------------------------- */

double PairGranularSuperellipsoidOMP::memory_usage()
{
  double bytes = memory_usage_thr();
  bytes += PairGranularSuperellipsoid::memory_usage();
  bytes += static_cast<double>(heat.capacity()) * sizeof(double);
  for (const auto &s : scratch)
    bytes += static_cast<double>(s.copies.size()) * sizeof(GranularModelSuperellipsoid);
  return bytes;
}
