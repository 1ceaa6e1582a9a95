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

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/superellipsoid/omp,PairGranularSuperellipsoidOMP);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_SUPERELLIPSOID_OMP_H
#define LMP_PAIR_GRANULAR_SUPERELLIPSOID_OMP_H

#include "pair_granular_superellipsoid.h"
#include "thr_omp.h"

namespace LAMMPS_NS {

class PairGranularSuperellipsoidOMP : public PairGranularSuperellipsoid, public ThrOMP {
 public:
  PairGranularSuperellipsoidOMP(class LAMMPS *);

  void compute(int, int) override;
  double memory_usage() override;

 protected:
  void tally(int, int, int, int, const double *, const double *, void *) override;

 private:
  int copies_version;          // models_version of the threads' model copies
  std::vector<double> heat;    // heat flow of threads 1 .. nthreads-1 (owned + ghost atoms)

  void thread_models(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
