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

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(fabric/superellipsoid,ComputeFabricSuperellipsoid);
// clang-format on
#else

#ifndef LMP_COMPUTE_FABRIC_SUPERELLIPSOID_H
#define LMP_COMPUTE_FABRIC_SUPERELLIPSOID_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

// compute fabric with the contacts of pair_style granular/superellipsoid: the contacts its
// contact() finds, their normals and forces (not the line of centres of overlapping bounding
// spheres); the same tensors, keywords and output as compute fabric
class ComputeFabricSuperellipsoid : public Compute {
 public:
  ComputeFabricSuperellipsoid(class LAMMPS *, int, char **);
  ~ComputeFabricSuperellipsoid() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void compute_vector() override;
  double compute_scalar() override;
  double memory_usage() override;

 private:
  enum Tensor { CONTACT, BRANCH, FORCE_NORMAL, FORCE_TANGENTIAL };
  std::vector<Tensor> tensors;    // in the order requested
  int **type_filter;              // type pairs included (nullptr: all)

  class PairGranularSuperellipsoid *pair;
  class NeighList *list;

  // what the tensors need of one contact on this rank
  struct Sample {
    double normal[3];      // contact normal (unit, sign irrelevant)
    double branch[3];      // centre-to-centre vector x_i - x_j
    double fnormal;        // normal force magnitude, repulsive > 0
    double ftangential;    // tangential force magnitude
  };
  std::vector<Sample> samples;

  double gather_contacts();
};

}    // namespace LAMMPS_NS

#endif
#endif
