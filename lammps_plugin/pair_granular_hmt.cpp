/* ----------------------------------------------------------------------
   pair granular/hmt

   Hertz normal force, Mindlin tangential force with contact history, Tsuji
   damping on both, Coulomb limit: paper Eqs. (3)-(4) for one material. The
   force on i from j, with overlap xi = r_i + r_j - |r_ij|, unit normal n from
   j to i, R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j), a = sqrt(R* xi):

     F_n   = kn a xi - eta v_n,              kn = 4/3 E/(2(1 - nu^2))
     eta   = alpha(e) sqrt(m* kn a)          (stock "tsuji")
     F_t   = -kt a s - eta v_t,              kt = 8 E/(4(2 - nu)(1 + nu))
     |F_t| <= mu |F_n|, on sliding s is reset so that F_t = mu |F_n| F_t/|F_t|

   s is the cumulative tangential displacement, kept per contact by a fix
   NEIGH_HISTORY, rotated into the tangent plane each step (magnitude kept)
   and zeroed when the contact opens: the same state and update rules as
   stock pair granular with "hertz/material E e nu tangential mindlin NULL
   1.0 mu damping tsuji", whose history layout (3 values per contact) and fix
   ID this style shares, so a restart of either continues with the other.

   Specialisation: one material (scalar coefficients), planar motion (the z
   components of x, v, n, s and the x, y components of omega vanish
   identically; they are not computed, which changes no bit of the result),
   no rolling/twisting/cohesion, no rigid bodies or frozen atoms. The
   arithmetic of every retained term is done in the order of the stock
   version compiled against (pair_granular_hmt_kernel.h), so forces, torques
   and history equal stock's bit for bit on the same neighbor list.

   This file is the LAMMPS glue: arguments, checks, the gather of touching
   pairs into batches and the scatter of the kernel's results. The kernel is
   in pair_granular_hmt_kernel.h/.cpp, the generation-specific lifecycle in
   PairGranularHMTBase (granular_2021/ or granular_2023/).
------------------------------------------------------------------------- */

#include "pair_granular_hmt.h"
#include "parameter_ranges.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "update.h"

#include <cstdint>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace GranularHMT;

namespace {

// Read access to the per-atom fix data a restart file left in Modify (protected there, no public API in
// any tested release): the only way to check the history's layout before a fix reads it, and to find
// 4 Jul 2026's per-instance history ID. Names the members through a derived class, no cast.
struct ModifyRestartInfo : public Modify {
  static char **Modify::*ids() { return &ModifyRestartInfo::id_restart_peratom; }
  static char **Modify::*styles() { return &ModifyRestartInfo::style_restart_peratom; }
  static int *Modify::*index() { return &ModifyRestartInfo::index_restart_peratom; }
  static int *Modify::*used() { return &ModifyRestartInfo::used_restart_peratom; }
};

/* ----------------------------------------------------------------------
   pair_style granular/hmt [kernel auto|avx512|avx2|generic]: the kernel to use
------------------------------------------------------------------------- */

// the kernel the "kernel" keyword asks for; auto: the widest this CPU has
Isa choose_kernel(const std::string &want, Error *error)
{
  if (want != "auto" && want != "avx512" && want != "avx2" && want != "generic")
    error->all(FLERR, "Illegal pair_style granular/hmt kernel value '{}': must be auto, avx512, avx2 or generic",
               want);
  if (want == "generic") return Isa::generic;
  if (want == "auto")
    return isa_on_cpu(Isa::avx512) ? Isa::avx512 : isa_on_cpu(Isa::avx2) ? Isa::avx2 : Isa::generic;
  const Isa isa = want == "avx512" ? Isa::avx512 : Isa::avx2;
  if (!isa_built(isa))
    error->all(FLERR, "Pair granular/hmt: kernel {}, but the plugin has no {} kernel", want, want);
  if (isa == Isa::avx512 && !isa_on_cpu(isa))
    error->all(FLERR, "Pair granular/hmt: kernel avx512, but this CPU has no AVX-512 (avx512f)");
  if (isa == Isa::avx2 && !isa_on_cpu(isa))
    error->all(FLERR, "Pair granular/hmt: kernel avx2, but this CPU has no AVX2");
  return isa;
}

Isa parse_style_args(int narg, char **arg, Error *error)
{
  std::string kernel = "auto";
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (strcmp(arg[iarg], "kernel") != 0)
      error->all(FLERR, "Illegal pair_style granular/hmt argument '{}': the only keyword is "
                 "'kernel auto|avx512|avx2|generic'", arg[iarg]);
    if (iarg + 1 >= narg)
      error->all(FLERR, "Illegal pair_style granular/hmt kernel: missing value (auto, avx512, avx2 or generic)");
    kernel = arg[iarg + 1];
  }
  return choose_kernel(kernel, error);
}

/* ----------------------------------------------------------------------
   pair_coeff * * E e nu mu: checked here, stored by the lifecycle
------------------------------------------------------------------------- */

struct Material {
  double E, e, nu, mu;
};

Material parse_material(int narg, char **arg, LAMMPS *lmp)
{
  Error *error = lmp->error;
  if (narg != 6)
    error->all(FLERR, "Illegal pair_coeff command for pair granular/hmt: expected 'pair_coeff * * E e nu mu' "
               "(one material for all types; the contact model is fixed: hertz/material, tangential "
               "mindlin NULL 1.0, damping tsuji)");
  const int ntypes = lmp->atom->ntypes;
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, ntypes, jlo, jhi, error);
  if (ilo != 1 || ihi != ntypes || jlo != 1 || jhi != ntypes)
    error->all(FLERR, "Pair granular/hmt models one material for all atom types: use 'pair_coeff * * E e nu mu' "
               "(per-type coefficients need stock pair granular)");

  Material m;
  m.E = utils::numeric(FLERR, arg[2], false, lmp);
  m.e = utils::numeric(FLERR, arg[3], false, lmp);
  m.nu = utils::numeric(FLERR, arg[4], false, lmp);
  m.mu = utils::numeric(FLERR, arg[5], false, lmp);
  // the ranges of inputs/parameters.txt, which the decks check too
  using namespace ParameterRanges;
  if (!E_ok(m.E)) error->all(FLERR, "Pair granular/hmt: Young's modulus E = {} {}", m.E, E_rule);
  if (!e_ok(m.e)) error->all(FLERR, "Pair granular/hmt: restitution coefficient e = {} {}", m.e, e_rule);
  if (!nu_ok(m.nu)) error->all(FLERR, "Pair granular/hmt: Poisson's ratio nu = {} {}", m.nu, nu_rule);
  if (!mu_ok(m.mu)) error->all(FLERR, "Pair granular/hmt: friction coefficient mu = {} {}", m.mu, mu_rule);
  return m;
}

/* ----------------------------------------------------------------------
   Before the history fix is created: the contact history a restart file
   holds for a fix NEIGH_HISTORY whose ID matches id_pattern (stock's ID).
   Returns that ID ("" if none). A history of another layout (stock with
   another tangential model, rolling, twisting) would misplace every value
   when read with 3 values per contact: refused.
------------------------------------------------------------------------- */

std::string restart_history(LAMMPS *lmp, const char *id_pattern, int size_history)
{
  Modify *modify = lmp->modify;
  Atom *atom = lmp->atom;
  const int nstored = modify->nfix_restart_peratom;
  if (nstored == 0 || atom->extra == nullptr) return "";
  char **ids = modify->*ModifyRestartInfo::ids();
  char **styles = modify->*ModifyRestartInfo::styles();
  const int *index = modify->*ModifyRestartInfo::index();
  const int *used = modify->*ModifyRestartInfo::used();

  int nth = -1, found = 0;
  std::string id;
  for (int k = 0; k < nstored; k++)
    if (!used[k] && utils::strmatch(ids[k], id_pattern) && strcmp(styles[k], "NEIGH_HISTORY") == 0) {
      nth = index[k];
      id = ids[k];
      found++;
    }
  if (found == 0) return "";
  if (found > 1)
    lmp->error->all(FLERR, "Pair granular/hmt: the restart file holds {} contact histories of pair granular "
                    "styles; it can take over one", found);

  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double *extra = atom->extra[i];
    int m = 0;
    for (int k = 0; k < nth; k++) m += static_cast<int>(extra[m]);
    const int length = static_cast<int>(extra[m]);
    const int npartner = static_cast<int>(extra[m + 1]);
    if (length != 2 + npartner * (size_history + 1)) bad = 1;
  }
  int anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, lmp->world);
  if (anybad)
    lmp->error->all(FLERR, "Pair granular/hmt: the restart file's contact history (fix {}) does not hold {} "
                    "values per contact: it was written by pair granular with another contact model", id,
                    size_history);
  return id;
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairGranularHMT::PairGranularHMT(LAMMPS *lmp) :
    PairGranularHMTBase(lmp), kernel_isa(choose_kernel("auto", error)), kernel_logged(-1)
{
}

void PairGranularHMT::settings(int narg, char **arg)
{
  kernel_isa = parse_style_args(narg, arg, error);
  settings_lifecycle();
}

void PairGranularHMT::coeff(int narg, char **arg)
{
  const Material m = parse_material(narg, arg, lmp);
  set_material(m.E, m.e, m.nu, m.mu);
}

void PairGranularHMT::init_style()
{
  check_scene();
  // on the first init, before the history fix exists: the restart file's history, checked
  init_lifecycle(fix_history ? std::string() : restart_history(lmp, history_id_pattern(), SIZE_HISTORY));
}

/* ----------------------------------------------------------------------
   checks common to both generations: what the specialisation does not model
------------------------------------------------------------------------- */

void PairGranularHMT::check_scene()
{
  if (domain->dimension != 2)
    error->all(FLERR, "Pair granular/hmt is planar: it requires dimension 2 (use stock pair granular in 3d)");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair granular/hmt requires atom attributes radius, rmass, omega and torque "
               "(atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair granular/hmt requires ghost atoms store velocity: use comm_modify vel yes");
  if (force->pair != this)
    error->all(FLERR, "Pair granular/hmt cannot be used as a sub-style of pair hybrid");
  if (!allocated) error->all(FLERR, "Pair granular/hmt: pair_coeff * * E e nu mu is not set");

  for (int i = 0; i < modify->nfix; i++) {
    const Fix *ifix = modify->fix[i];
    if (ifix->rigid_flag)
      error->all(FLERR, "Pair granular/hmt does not model rigid bodies (fix {}): use stock pair granular",
                 ifix->style);
    if (utils::strmatch(ifix->style, "^freeze") || utils::strmatch(ifix->style, "^pour") ||
        utils::strmatch(ifix->style, "^deposit"))
      error->all(FLERR, "Pair granular/hmt does not support fix {}: use stock pair granular", ifix->style);
  }

  if (comm->me == 0 && static_cast<int>(kernel_isa) != kernel_logged)
    utils::logmesg(lmp, "Pair granular/hmt: {} contact kernel\n", isa_name(kernel_isa));
  kernel_logged = static_cast<int>(kernel_isa);
}

/* ----------------------------------------------------------------------
   the planar specialisation holds only if nothing moves out of the plane:
   check it once per run (fix enforce2d keeps it so)
------------------------------------------------------------------------- */

void PairGranularHMT::setup()
{
  const double *const *x = atom->x;
  const double *const *v = atom->v;
  const double *const *omega = atom->omega;
  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (x[i][2] != 0.0 || v[i][2] != 0.0 || omega[i][0] != 0.0 || omega[i][1] != 0.0) bad = 1;
  int anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad)
    error->all(FLERR, "Pair granular/hmt is planar: every atom needs z = 0, v_z = 0 and omega_x = omega_y = 0 "
               "(use fix enforce2d)");
}

/* ---------------------------------------------------------------------- */

void PairGranularHMT::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  // identical particles (this scene): R* and m* are the same for every pair
  // and are computed once, with the same expressions (so the same values)
  const int nall = atom->nlocal + atom->nghost;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  bool identical = nall > 0;
  if (identical) {
    // compared as bit patterns without an early exit, so that the compiler vectorises the scan (1-2 % of a
    // step otherwise): equal bits are equal values; +0 and -0 take the general path
    uint64_t r0, m0, differ = 0;
    std::memcpy(&r0, radius, sizeof r0);
    std::memcpy(&m0, rmass, sizeof m0);
    for (int i = 1; i < nall; i++) {
      uint64_t r, m;
      std::memcpy(&r, radius + i, sizeof r);
      std::memcpy(&m, rmass + i, sizeof m);
      differ |= (r ^ r0) | (m ^ m0);
    }
    identical = differ == 0;
  }

  const bool update_history = !update->setupflag;
  // mu = 0: no tangential force and no torque (F_t is limited to mu |F_n| = 0), so the frictionless
  // variant computes the normal force only (docs/pair_granular_hmt.md)
  const bool friction_on = friction != 0.0;
  const Kernel kernel = select_kernel({stock_order(), kernel_isa, update_history, identical, friction_on});
  with_flags(
      [&](auto newton_pair, auto ev, auto identical_, auto friction_) {
        eval<decltype(newton_pair)::value, decltype(ev)::value, decltype(identical_)::value,
             decltype(friction_)::value>(kernel);
      },
      force->newton_pair != 0, evflag != 0, identical, friction_on);
}

/* ----------------------------------------------------------------------
   The inner loop, in three passes over batches of up to BATCH contacts:
     gather:  walk the neighbor lists, skip open pairs (zeroing a history
              that just opened), copy the inputs of touching pairs;
     kernel:  the contact law and the Coulomb limit, branch-free over the
              batch so that the compiler can pair contacts in SIMD
              registers (sqrt and division are correctly rounded in
              vector form too); out: the force and torque terms;
     scatter: in the neighbor-list order, the history store and the sums
              into f and torque.
   Per contact the arithmetic is that of stock pair granular for its
   retained terms, in the same order: the dropped z terms are exact zeros
   there (x + 0 = x), a selected branch value equals the branch taken, and
   f, torque receive their terms in the same sequence. So the results are
   the same bits as stock's on the same neighbor list.
------------------------------------------------------------------------- */

template <bool NEWTON_PAIR, bool EVFLAG, bool IDENTICAL, bool FRICTION>
void PairGranularHMT::eval(const Kernel kernel)
{
  if (list->inum == 0) return;    // (a rank without atoms may have no per-atom arrays at all)
  const double *const x = atom->x[0];
  const double *const v = atom->v[0];
  const double *const omega = atom->omega[0];
  double *const f = atom->f[0];
  double *const torque = atom->torque[0];
  const double *const radius = atom->radius;
  const double *const rmass = atom->rmass;
  const int nlocal = atom->nlocal;

  ContactLaw law;
  law.kn = kn;
  law.kt = kt;
  law.damp_coeff = damp_coeff;
  law.mu = friction;
  law.dt = update->dt;
  // identical particles: the pair constants (stock's expressions, evaluated once)
  const double r0 = IDENTICAL ? radius[0] : 0.0, m0 = IDENTICAL ? rmass[0] : 0.0;
  law.r0 = r0;
  law.radsum0 = r0 + r0;
  law.reff0 = IDENTICAL ? r0 * r0 / law.radsum0 : 0.0;
  law.meff0 = IDENTICAL ? m0 * m0 / (m0 + m0) : 0.0;
  const double radsumsq0 = law.radsum0 * law.radsum0;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  int **const firsttouch = fix_history->firstflag;
  double **const firsthistory = fix_history->firstvalue;

  ContactBatch b;    // on the stack, uninitialised
  int n = 0;
  int ii = 0, jj = 0;

  while (true) {
    // gather touching pairs until the batch is full or the lists are done
    for (; ii < inum; ii++, jj = 0) {
      const int i = ilist[ii];
      const double xi = x[3 * i], yi = x[3 * i + 1];
      const double vxi = v[3 * i], vyi = v[3 * i + 1];
      const double wzi = omega[3 * i + 2];
      const double radi = IDENTICAL ? r0 : radius[i];
      const int *const jlist = firstneigh[i];
      const int jnum = numneigh[i];
      int *const touch = firsttouch[i];
      double *const allhistory = firsthistory[i];

      for (; jj < jnum && n < BATCH; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const double delx = xi - x[3 * j];
        const double dely = yi - x[3 * j + 1];
        const double rsq = delx * delx + dely * dely;
        const double radj = IDENTICAL ? r0 : radius[j];
        double *const history = &allhistory[SIZE_HISTORY * jj];

        if (!(rsq < (IDENTICAL ? radsumsq0 : (radi + radj) * (radi + radj)))) {
          // open contact: its history is zero (the fix zeroes new entries)
          if (touch[jj]) {
            touch[jj] = 0;
            history[0] = history[1] = history[2] = 0.0;
          }
          continue;
        }
        touch[jj] = 1;

        b.delx[n] = delx;
        b.dely[n] = dely;
        b.vr1[n] = vxi - v[3 * j];
        b.vr2[n] = vyi - v[3 * j + 1];
        if (FRICTION) {
          b.wr3[n] = radi * wzi + radj * omega[3 * j + 2];
          b.h0[n] = history[0];
          b.h1[n] = history[1];
        }
        if (!IDENTICAL) {
          b.radi[n] = radi;
          b.radj[n] = radj;
          b.mi[n] = rmass[i];
          b.mj[n] = rmass[j];
        }
        b.i[n] = i;
        b.j[n] = j;
        if (FRICTION) b.history[n] = history;
        n++;
      }
      if (n == BATCH) break;
    }
    if (n == 0) break;

    kernel(b, law, n);

    // scatter in list order; the contacts of one i are consecutive and no
    // other contact of the batch touches f[i] meanwhile (j != i), so its sums
    // run in registers in the same order as through memory
    int icur = b.i[0];
    double fxi = f[3 * icur], fyi = f[3 * icur + 1], tzi = torque[3 * icur + 2];
    for (int k = 0; k < n; k++) {
      const int i = b.i[k], j = b.j[k];
      if (i != icur) {
        f[3 * icur] = fxi;
        f[3 * icur + 1] = fyi;
        torque[3 * icur + 2] = tzi;
        icur = i;
        fxi = f[3 * i];
        fyi = f[3 * i + 1];
        tzi = torque[3 * i + 2];
      }
      const double fx = b.fx[k], fy = b.fy[k];
      fxi += fx;
      fyi += fy;
      if (FRICTION) {
        double *const history = b.history[k];
        history[0] = b.h0[k];
        history[1] = b.h1[k];
        tzi -= b.ti[k];
      }
      if (NEWTON_PAIR || j < nlocal) {
        f[3 * j] -= fx;
        f[3 * j + 1] -= fy;
        if (FRICTION) torque[3 * j + 2] -= b.tj[k];
      }
      if (EVFLAG) ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, 0.0, 0.0, fx, fy, 0.0, b.delx[k], b.dely[k], 0.0);
    }
    f[3 * icur] = fxi;
    f[3 * icur + 1] = fyi;
    torque[3 * icur + 2] = tzi;
    n = 0;
  }
}
