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

/* ----------------------------------------------------------------------
   The fabric tensors of compute fabric (GRANULAR package; Ouadfel and
   Rothenburg, Mech. Mater. 33 (2001) 201-221), same keywords, definitions and
   output, over the contacts of pair_style granular/superellipsoid: the pairs
   its contact() finds in contact, with their contact normals n and forces.
   Over the Nc contacts, with symmetric tensors stored xx yy zz xy xz yz:
     phi = sum n n / Nc                         (trace 1)
     C   = 15/2 (phi - tr(phi)/3 I)             contact
     w   = 1 / (Nc (1 + C:nn))                  (inverse of the normal density)
     D   = sum w d d / |d|,   B  = 15/(2 tr D) (D - tr(D)/3 I)      branch
     N   = sum w n n f_n,     Fn = 15/(2 tr N) (N - tr(N)/3 I)      force/normal
     T   = sum w n n |f_t|,   Ft = 5/tr(N)     (T - tr(T)/3 I)      force/tangential
   (the formulas of compute fabric's code). d = x_i - x_j is the
   centre-to-centre vector, as in compute fabric, weighted by w at the true
   normal n; for spheres n = d/|d| and these are compute fabric's tensors.
   A tensor whose normalising trace is zero is zero (compute fabric divides).
------------------------------------------------------------------------- */

#include "compute_fabric_superellipsoid.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "math_extra.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_granular_superellipsoid.h"
#include "tokenizer.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {

// a:nn for a symmetric tensor a (xx yy zz xy xz yz) and a vector n
inline double contract(const double *a, const double *n)
{
  return a[0] * n[0] * n[0] + a[1] * n[1] * n[1] + a[2] * n[2] * n[2] +
      2.0 * (a[3] * n[0] * n[1] + a[4] * n[0] * n[2] + a[5] * n[1] * n[2]);
}

// t += w u u^T
inline void add_dyad(double *t, double w, const double *u)
{
  t[0] += w * u[0] * u[0];
  t[1] += w * u[1] * u[1];
  t[2] += w * u[2] * u[2];
  t[3] += w * u[0] * u[1];
  t[4] += w * u[0] * u[2];
  t[5] += w * u[1] * u[2];
}

// out = scale (t - tr(t)/3 I)
inline void deviator(const double *t, double scale, double *out)
{
  const double third = (t[0] + t[1] + t[2]) / 3.0;
  for (int k = 0; k < 6; k++) out[k] = scale * (t[k] - (k < 3 ? third : 0.0));
}

}    // namespace

/* ---------------------------------------------------------------------- */

ComputeFabricSuperellipsoid::ComputeFabricSuperellipsoid(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), type_filter(nullptr), pair(nullptr), list(nullptr)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "compute fabric/superellipsoid", error);

  // compute fabric's cutoff style: kept so that its inputs work unchanged; either way the
  // pairs in contact are those the pair style finds
  if (strcmp(arg[3], "type") != 0 && strcmp(arg[3], "radius") != 0)
    error->all(FLERR, "Illegal compute fabric/superellipsoid cutoff {}: expected type or radius",
               arg[3]);

  const int ntypes = atom->ntypes;
  for (int iarg = 4; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "contact") == 0) {
      tensors.push_back(CONTACT);
    } else if (strcmp(arg[iarg], "branch") == 0) {
      tensors.push_back(BRANCH);
    } else if (strcmp(arg[iarg], "force/normal") == 0) {
      tensors.push_back(FORCE_NORMAL);
    } else if (strcmp(arg[iarg], "force/tangential") == 0) {
      tensors.push_back(FORCE_TANGENTIAL);
    } else if (strcmp(arg[iarg], "type/include") == 0) {
      if (iarg + 2 >= narg)
        utils::missing_cmd_args(FLERR, "compute fabric/superellipsoid type/include", error);
      if (!type_filter) {
        memory->create(type_filter, ntypes + 1, ntypes + 1, "fabric/superellipsoid:type_filter");
        for (int i = 0; i <= ntypes; i++)
          for (int j = 0; j <= ntypes; j++) type_filter[i][j] = 0;
      }
      // every type of the first list with every type of the second, both ways
      for (const auto &ifield : Tokenizer(arg[iarg + 1], ",").as_vector()) {
        int ilo, ihi;
        utils::bounds(FLERR, ifield, 1, ntypes, ilo, ihi, error);
        for (const auto &jfield : Tokenizer(arg[iarg + 2], ",").as_vector()) {
          int jlo, jhi;
          utils::bounds(FLERR, jfield, 1, ntypes, jlo, jhi, error);
          for (int itype = ilo; itype <= ihi; itype++)
            for (int jtype = jlo; jtype <= jhi; jtype++)
              type_filter[itype][jtype] = type_filter[jtype][itype] = 1;
        }
      }
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown compute fabric/superellipsoid keyword: {}", arg[iarg]);
    }
  }
  if (tensors.empty())
    error->all(FLERR,
               "Compute fabric/superellipsoid needs at least one tensor: contact, branch, "
               "force/normal or force/tangential");

  vector_flag = 1;
  size_vector = 6 * static_cast<int>(tensors.size());
  extvector = 0;
  scalar_flag = 1;
  extscalar = 1;
  vector = new double[size_vector];
}

/* ---------------------------------------------------------------------- */

ComputeFabricSuperellipsoid::~ComputeFabricSuperellipsoid()
{
  delete[] vector;
  memory->destroy(type_filter);
}

/* ---------------------------------------------------------------------- */

void ComputeFabricSuperellipsoid::init()
{
  pair = PairGranularSuperellipsoid::for_compute(lmp, this, "fabric");
}

/* ---------------------------------------------------------------------- */

void ComputeFabricSuperellipsoid::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   the contacts of pairs of group atoms (and of included types) on this rank,
   into samples; returns their number over all ranks. Each pair once: with
   newton pair off a pair with a ghost is in the lists of both owners, and
   the one that takes it is chosen by the IDs as in compute fabric
------------------------------------------------------------------------- */

double ComputeFabricSuperellipsoid::gather_contacts()
{
  // ghosts as their owners are now: the velocities were advanced after the step's forward
  // communication (final_integrate), positions may have been (fix deform); the same for
  // every number of ranks and newton setting
  comm->forward_comm();
  neighbor->build_one(list);

  double **const x = atom->x;
  const tagint *const tag = atom->tag;
  const int *const type = atom->type;
  const int *const mask = atom->mask;
  const double *const special_lj = force->special_lj;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  samples.clear();
  PairGranularSuperellipsoid::ContactReport report;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const tagint itag = tag[i];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0.0) continue;
      j &= NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      if (type_filter && !type_filter[type[i]][type[j]]) continue;

      // itag = jtag is possible for long cutoffs that include images of self
      if (newton_pair == 0 && j >= nlocal) {
        const tagint jtag = tag[j];
        if (itag > jtag) {
          if ((itag + jtag) % 2 == 0) continue;
        } else if (itag < jtag) {
          if ((itag + jtag) % 2 == 1) continue;
        } else {
          if (x[j][2] < x[i][2]) continue;
          if (x[j][2] == x[i][2]) {
            if (x[j][1] < x[i][1]) continue;
            if (x[j][1] == x[i][1] && x[j][0] < x[i][0]) continue;
          }
        }
      }

      if (!pair->contact(i, j, report)) continue;

      // F_i = -f_n n + F_t
      Sample s;
      double ft[3];
      for (int k = 0; k < 3; k++) {
        s.normal[k] = report.normal[k];
        s.branch[k] = x[i][k] - x[j][k];
        ft[k] = report.force[k] + report.fnormal * report.normal[k];
      }
      s.fnormal = report.fnormal;
      s.ftangential = MathExtra::len3(ft);
      samples.push_back(s);
    }
  }

  double nlocal_contacts = static_cast<double>(samples.size()), nc = 0.0;
  MPI_Allreduce(&nlocal_contacts, &nc, 1, MPI_DOUBLE, MPI_SUM, world);
  return nc;
}

/* ---------------------------------------------------------------------- */

double ComputeFabricSuperellipsoid::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  scalar = gather_contacts();
  return scalar;
}

/* ---------------------------------------------------------------------- */

void ComputeFabricSuperellipsoid::compute_vector()
{
  invoked_vector = update->ntimestep;
  const double nc = gather_contacts();
  scalar = nc;
  for (int k = 0; k < size_vector; k++) vector[k] = 0.0;
  if (nc == 0.0) return;

  // the contact tensor first: its weights w enter the others

  double local[18] = {0.0}, phi[6];
  for (const Sample &s : samples) add_dyad(local, 1.0, s.normal);
  MPI_Allreduce(local, phi, 6, MPI_DOUBLE, MPI_SUM, world);
  for (double &p : phi) p /= nc;
  double contact_tensor[6];
  deviator(phi, 7.5, contact_tensor);

  // D, N, T of the header
  for (double &v : local) v = 0.0;
  double *D = local, *N = local + 6, *T = local + 12;
  for (const Sample &s : samples) {
    const double w = 1.0 / (nc * (1.0 + contract(contact_tensor, s.normal)));
    add_dyad(D, w / MathExtra::len3(s.branch), s.branch);
    add_dyad(N, w * s.fnormal, s.normal);
    add_dyad(T, w * s.ftangential, s.normal);
  }
  double sums[18];
  MPI_Allreduce(local, sums, 18, MPI_DOUBLE, MPI_SUM, world);
  D = sums;
  N = sums + 6;
  T = sums + 12;
  const double trace_D = D[0] + D[1] + D[2], trace_N = N[0] + N[1] + N[2];

  // a tensor whose normalising trace vanishes (no normal force at all) is left zero
  double branch_tensor[6] = {0.0}, fn_tensor[6] = {0.0}, ft_tensor[6] = {0.0};
  if (trace_D != 0.0) deviator(D, 7.5 / trace_D, branch_tensor);
  if (trace_N != 0.0) {
    deviator(N, 7.5 / trace_N, fn_tensor);
    deviator(T, 5.0 / trace_N, ft_tensor);
  }

  for (size_t m = 0; m < tensors.size(); m++) {
    const double *t = contact_tensor;
    if (tensors[m] == BRANCH) t = branch_tensor;
    if (tensors[m] == FORCE_NORMAL) t = fn_tensor;
    if (tensors[m] == FORCE_TANGENTIAL) t = ft_tensor;
    for (int k = 0; k < 6; k++) vector[6 * m + k] = t[k];
  }
}

/* ---------------------------------------------------------------------- */

double ComputeFabricSuperellipsoid::memory_usage()
{
  double bytes = (double) samples.capacity() * sizeof(Sample);
  if (type_filter) bytes += (double) (atom->ntypes + 1) * (atom->ntypes + 1) * sizeof(int);
  return bytes;
}
