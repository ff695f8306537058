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
   version compiled against (StockArithmetic below), so forces, torques and
   history equal stock's bit for bit on the same neighbor list.
------------------------------------------------------------------------- */

#include "pair_granular_hmt.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "math_special.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

using namespace LAMMPS_NS;

namespace {

// threshold of the history frame update, relative to the Coulomb limit (stock's value)
constexpr double FRAME_EPS = 1.0e-10;

// Tsuji's damping coefficient alpha(e) (Tsuji et al. 1992 fit), summed as the stock version does
double tsuji_alpha_2021(double e)
{
  using MathSpecial::cube;
  using MathSpecial::powint;
  using MathSpecial::square;
  return 1.2728 - 4.2783 * e + 11.087 * square(e) - 22.348 * cube(e) + 27.467 * powint(e, 4) -
      18.022 * powint(e, 5) + 4.8218 * powint(e, 6);
}

double tsuji_alpha_2023(double e)
{
  using MathSpecial::cube;
  using MathSpecial::powint;
  using MathSpecial::square;
  double alpha = 1.2728 - 4.2783 * e + 11.087 * square(e);
  alpha += -22.348 * cube(e) + 27.467 * powint(e, 4);
  alpha += -18.022 * powint(e, 5) + 4.8218 * powint(e, 6);
  return alpha;
}

// The terms whose operation order differs between the stock versions: LAMMPS 29Sep2021's pair granular
// and the 2023 rewrite (GranularModel, gran_sub_mod_normal/damping/tangential). Same mathematics, other
// roundings; each is that version's order.
struct StockArithmetic2021 {
  static double alpha(double e) { return tsuji_alpha_2021(e); }
  // Hertz force kn a xi, as (kn xi) a
  static inline double hertz(double kn, double a, double delta) { return kn * delta * a; }
  // eta = alpha sqrt(m* kn a)
  static inline double eta(double alpha, double meff, double kn, double a, double /*fne*/, double /*delta*/)
  {
    return alpha * sqrt(meff * (kn * a));
  }
  // Coulomb limit: s = -(mu F_n F_t/|F_t| + eta v_t)/k_t, F_t scaled onto the limit
  static inline void slide(double fscrit, double fs, double kinv, double damp, double vtr1, double vtr2,
                           double &fs1, double &fs2, double &h0, double &h1)
  {
    h0 = kinv * (fscrit * fs1 / fs + damp * vtr1);
    h1 = kinv * (fscrit * fs2 / fs + damp * vtr2);
    const double ratio = fscrit / fs;
    fs1 *= ratio;
    fs2 *= ratio;
  }
};

struct StockArithmetic2023 {
  static double alpha(double e) { return tsuji_alpha_2023(e); }
  // Hertz force k a xi, as (k a) xi
  static inline double hertz(double kn, double a, double delta) { return kn * a * delta; }
  // eta = alpha sqrt(m* F_n / xi), zero for xi <= 0 (r rounded up to r_i + r_j)
  static inline double eta(double alpha, double meff, double /*kn*/, double /*a*/, double fne, double delta)
  {
    const double q = meff * fne / ((delta > 0.0) ? delta : 1.0);
    return alpha * sqrt((delta > 0.0) ? ((0.0 > q) ? 0.0 : q) : 0.0);
  }
  // Coulomb limit: F_t scaled onto the limit first, then s = -(F_t + eta v_t)/k_t
  static inline void slide(double fscrit, double fs, double kinv, double damp, double vtr1, double vtr2,
                           double &fs1, double &fs2, double &h0, double &h1)
  {
    const double ratio = fscrit / fs;
    fs1 *= ratio;
    fs2 *= ratio;
    h0 = kinv * (fs1 + damp * vtr1);
    h1 = kinv * (fs2 + damp * vtr2);
  }
};

// the 2023 rewrite before its synchronized-Verlet rework (tested: 4 Feb 2025): the Coulomb limit's ratio
// as fscrit * (1 / |F_t|)
struct StockArithmetic2025 : StockArithmetic2023 {
  static inline void slide(double fscrit, double fs, double kinv, double damp, double vtr1, double vtr2,
                           double &fs1, double &fs2, double &h0, double &h1)
  {
    const double ratio = fscrit * (1.0 / fs);
    fs1 *= ratio;
    fs2 *= ratio;
    h0 = kinv * (fs1 + damp * vtr1);
    h1 = kinv * (fs2 + damp * vtr2);
  }
};

// the order of the version compiled against (lammps_compat.h)
#if DISLOCATION_STOCK_GRANULAR_MODEL
using StockArithmetic =
    std::conditional<Compat::has_synchronized_verlet<Granular_NS::GranularModel>::value, StockArithmetic2023,
                     StockArithmetic2025>::type;
#else
using StockArithmetic = StockArithmetic2021;
#endif

// read access to the per-atom fix data a restart file left in Modify (protected there)
struct ModifyRestartInfo : public Modify {
  static char **Modify::*ids() { return &ModifyRestartInfo::id_restart_peratom; }
  static char **Modify::*styles() { return &ModifyRestartInfo::style_restart_peratom; }
  static int *Modify::*index() { return &ModifyRestartInfo::index_restart_peratom; }
  static int *Modify::*used() { return &ModifyRestartInfo::used_restart_peratom; }
};

// the contact kernels (pair_style keyword kernel), each the same correctly rounded operations
enum { KERNEL_GENERIC = 0, KERNEL_AVX2 = 1, KERNEL_AVX512 = 2 };
const char *const KERNEL_NAMES[] = {"generic", "AVX2", "AVX-512"};

// the kernel the "kernel" keyword asks for; auto: the widest this CPU has
int choose_kernel(const std::string &want, Error *error);

}    // namespace

constexpr int PairGranularHMT::SIZE_HISTORY;

/* ----------------------------------------------------------------------
   pair_style granular/hmt [kernel auto|avx512|avx2|generic]: the kernel to use
------------------------------------------------------------------------- */

namespace {
int parse_style_args(int narg, char **arg, Error *error)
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
}    // namespace

/* ----------------------------------------------------------------------
   pair_coeff * * E e nu mu: checked here, stored per version
------------------------------------------------------------------------- */

namespace {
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
  if (!(m.E > 0.0)) error->all(FLERR, "Pair granular/hmt: Young's modulus E must be > 0");
  if (!(m.e > 0.0 && m.e <= 1.0))
    error->all(FLERR, "Pair granular/hmt: restitution coefficient e must be in (0, 1]");
  if (!(m.nu > -1.0 && m.nu <= 0.5)) error->all(FLERR, "Pair granular/hmt: Poisson's ratio must be in (-1, 0.5]");
  if (!(m.mu >= 0.0)) error->all(FLERR, "Pair granular/hmt: friction coefficient mu must be >= 0");
  return m;
}

// stock's contact stiffnesses for one material (its expressions, so its values)
double hertz_kn(double E, double nu)
{
  return 4.0 / 3.0 * (1.0 / ((1.0 - nu * nu) / E + (1.0 - nu * nu) / E));
}
}    // namespace

/* ----------------------------------------------------------------------
   checks common to both versions: what the specialisation does not model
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

  if (comm->me == 0 && kernel_isa != kernel_logged)
    utils::logmesg(lmp, "Pair granular/hmt: {} contact kernel\n", KERNEL_NAMES[kernel_isa]);
  kernel_logged = kernel_isa;
}

/* ----------------------------------------------------------------------
   Before the history fix is created: the contact history a restart file
   holds for a fix NEIGH_HISTORY whose ID matches id_pattern (stock's ID).
   Returns that ID ("" if none). A history of another layout (stock with
   another tangential model, rolling, twisting) would misplace every value
   when read with 3 values per contact: refused.
------------------------------------------------------------------------- */

namespace {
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
  const int key = (force->newton_pair ? 16 : 0) + (evflag ? 8 : 0) + (update_history ? 4 : 0) +
      (identical ? 2 : 0) + (friction_on ? 1 : 0);
  using Eval = void (PairGranularHMT::*)();
  static const Eval table[32] = {
#define HMT_EVAL_ROW(N, E, H) &PairGranularHMT::eval<N, E, H, 0, 0>, &PairGranularHMT::eval<N, E, H, 0, 1>, \
                              &PairGranularHMT::eval<N, E, H, 1, 0>, &PairGranularHMT::eval<N, E, H, 1, 1>
      HMT_EVAL_ROW(0, 0, 0), HMT_EVAL_ROW(0, 0, 1), HMT_EVAL_ROW(0, 1, 0), HMT_EVAL_ROW(0, 1, 1),
      HMT_EVAL_ROW(1, 0, 0), HMT_EVAL_ROW(1, 0, 1), HMT_EVAL_ROW(1, 1, 0), HMT_EVAL_ROW(1, 1, 1)
#undef HMT_EVAL_ROW
  };
  (this->*table[key])();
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

namespace {

#if defined(__GNUC__) || defined(__clang__)
#define HMT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define HMT_ALWAYS_INLINE inline
#endif

constexpr int BATCH = 128;

struct ContactBatch {
  // inputs
  double delx[BATCH], dely[BATCH];
  double vr1[BATCH], vr2[BATCH], wr3[BATCH];
  double h0[BATCH], h1[BATCH];                              // the displacement, updated in place
  double radi[BATCH], radj[BATCH], mi[BATCH], mj[BATCH];    // unequal particles only
  // outputs of the kernel: the force on i and the torques on i and j (ti, tj: subtracted)
  double fx[BATCH], fy[BATCH], ti[BATCH], tj[BATCH];
  // where each contact goes
  int i[BATCH], j[BATCH];
  double *history[BATCH];
};

struct ContactLaw {
  double kn, kt, damp_coeff, mu, dt;
  double r0, radsum0, reff0, meff0;    // identical particles
};

// the contact law for contacts [0, n) of the batch, up to the terms the scatter pass sums
template <int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
HMT_ALWAYS_INLINE void contact_kernel_body(ContactBatch &__restrict b,
                                            const ContactLaw &law, const int n)
{
  const double kn = law.kn, kt = law.kt, dampc = law.damp_coeff, mu = law.mu, dt = law.dt;
  const double radsum0 = law.radsum0, reff0 = law.reff0, meff0 = law.meff0;

  for (int k = 0; k < n; k++) {
    const double delx = b.delx[k], dely = b.dely[k];
    const double r = sqrt(delx * delx + dely * dely);
    const double rinv = 1.0 / r;
    const double nx = delx * rinv;
    const double ny = dely * rinv;
    const double vr1 = b.vr1[k], vr2 = b.vr2[k];
    const double vnnr = vr1 * nx + vr2 * ny;

    double radi, radj, radsum, reff, meff;
    if (IDENTICAL) {
      radi = radj = law.r0;
      radsum = radsum0;
      reff = reff0;
      meff = meff0;
    } else {
      radi = b.radi[k];
      radj = b.radj[k];
      radsum = radi + radj;
      reff = radi * radj / radsum;
      meff = b.mi[k] * b.mj[k] / (b.mi[k] + b.mj[k]);
    }
    const double delta = radsum - r;
    const double a = sqrt(delta * reff);

    // Hertz + Tsuji normal force
    const double fne = StockArithmetic::hertz(kn, a, delta);
    const double damp = StockArithmetic::eta(dampc, meff, kn, a, fne, delta);
    const double fntot = fne - damp * vnnr;
    if (!FRICTION) {
      // stock: F_t = +-0 on the Coulomb limit 0, so F = n F_n + (+-0) and the torque terms are +-0; the
      // history it stores then has no effect on any force (docs/pair_granular_hmt.md), it stays 0 here
      b.fx[k] = nx * fntot;
      b.fy[k] = ny * fntot;
      continue;
    }

    // relative tangential velocity of the contact point (omega along z only; wr3 is gathered with friction)
    const double wr3 = b.wr3[k];
    const double vtr1 = (vr1 - nx * vnnr) + ny * wr3;
    const double vtr2 = (vr2 - ny * vnnr) - nx * wr3;

    const double fscrit = mu * fabs(fntot);
    const double k_t = kt * a;

    double h0 = b.h0[k], h1 = b.h1[k];
    if (HISTORY_UPDATE) {
      // rotate the displacement into the current tangent plane, keep its length
      const double rsht = h0 * nx + h1 * ny;
      const bool rotate = fabs(rsht) * k_t > FRAME_EPS * fscrit;
      const double shrmag = sqrt(h0 * h0 + h1 * h1);
      const double p0 = h0 - rsht * nx;
      const double p1 = h1 - rsht * ny;
      const double prjmag = sqrt(p0 * p0 + p1 * p1);
      const double scale = (prjmag > 0) ? shrmag / ((prjmag > 0) ? prjmag : 1.0) : 0.0;
      h0 = rotate ? p0 * scale : h0;
      h1 = rotate ? p1 * scale : h1;
      h0 += vtr1 * dt;
      h1 += vtr2 * dt;
    }

    // Mindlin spring + damping
    double fs1 = -k_t * h0 - damp * vtr1;
    double fs2 = -k_t * h1 - damp * vtr2;
    const double fs = sqrt(fs1 * fs1 + fs2 * fs2);

    // Coulomb limit: past it the displacement is reset to give F_t on the limit (zero F_t without a
    // displacement). Both outcomes are computed and stock's branch is selected, so the batch stays
    // branch-free: the sliding contacts are not predictable at small mu.
    double slid1 = fs1, slid2 = fs2, slid_h0, slid_h1;
    StockArithmetic::slide(fscrit, fs, -1.0 / k_t, damp, vtr1, vtr2, slid1, slid2, slid_h0, slid_h1);
    const bool sliding = fs > fscrit;
    const bool reset = sliding && (h0 * h0 + h1 * h1 != 0.0);
    fs1 = reset ? slid1 : (sliding ? 0.0 : fs1);
    fs2 = reset ? slid2 : (sliding ? 0.0 : fs2);
    b.h0[k] = reset ? slid_h0 : h0;
    b.h1[k] = reset ? slid_h1 : h1;

    const double tor3 = nx * fs2 - ny * fs1;
    const double half_delta = 0.5 * delta;
    b.fx[k] = nx * fntot + fs1;
    b.fy[k] = ny * fntot + fs2;
    b.ti[k] = (radi - half_delta) * tor3;
    b.tj[k] = (radj - half_delta) * tor3;
  }
}

// the kernel compiled for the baseline ISA (SSE2: two contacts per vector) and, on x86-64 with
// GCC or Clang, also for AVX2 (four per vector) and AVX-512 (eight), chosen at run time. Neither
// target brings FMA into this code (-ffp-contract=off forbids contraction): the same correctly
// rounded operations, so the same bits.
template <int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
void contact_kernel_generic(ContactBatch &b, const ContactLaw &law, const int n)
{
  contact_kernel_body<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HMT_KERNEL_AVX2 1
template <int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
__attribute__((target("avx2"))) void contact_kernel_avx2(ContactBatch &b, const ContactLaw &law, const int n)
{
  contact_kernel_body<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
}

template <int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
__attribute__((target("avx512f,prefer-vector-width=512"))) void contact_kernel_avx512(ContactBatch &b,
                                                                                    const ContactLaw &law,
                                                                                    const int n)
{
  contact_kernel_body<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
}

#endif

int choose_kernel(const std::string &want, Error *error)
{
  if (want != "auto" && want != "avx512" && want != "avx2" && want != "generic")
    error->all(FLERR, "Illegal pair_style granular/hmt kernel value '{}': must be auto, avx512, avx2 or generic",
               want);
  if (want == "generic") return KERNEL_GENERIC;
#ifdef HMT_KERNEL_AVX2
  const bool has512 = __builtin_cpu_supports("avx512f"), has2 = __builtin_cpu_supports("avx2");
  if (want == "avx512" && !has512)
    error->all(FLERR, "Pair granular/hmt: kernel avx512, but this CPU has no AVX-512 (avx512f)");
  if (want == "avx2" && !has2) error->all(FLERR, "Pair granular/hmt: kernel avx2, but this CPU has no AVX2");
  if (want == "avx2") return KERNEL_AVX2;
  return has512 ? KERNEL_AVX512 : has2 ? KERNEL_AVX2 : KERNEL_GENERIC;
#else
  if (want != "auto")
    error->all(FLERR, "Pair granular/hmt: kernel {}, but the plugin has no {} kernel", want, want);
  return KERNEL_GENERIC;
#endif
}

template <int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
void contact_kernel(ContactBatch &b, const ContactLaw &law, const int n, const int isa)
{
#ifdef HMT_KERNEL_AVX2
  if (isa == KERNEL_AVX512) {
    contact_kernel_avx512<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
    return;
  }
  if (isa == KERNEL_AVX2) {
    contact_kernel_avx2<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
    return;
  }
#endif
  (void) isa;
  contact_kernel_generic<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n);
}

}    // namespace

template <int NEWTON_PAIR, int EVFLAG, int HISTORY_UPDATE, int IDENTICAL, int FRICTION>
void PairGranularHMT::eval()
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
  const int isa = kernel_isa;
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

    contact_kernel<HISTORY_UPDATE, IDENTICAL, FRICTION>(b, law, n, isa);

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


/* ======================================================================
   The lifecycle, per LAMMPS version (see the header)
====================================================================== */

#if DISLOCATION_STOCK_GRANULAR_MODEL

#include "GRANULAR/gran_sub_mod_normal.h"
#include "GRANULAR/gran_sub_mod_tangential.h"
#include "GRANULAR/granular_model.h"

/* ----------------------------------------------------------------------
   2023 and later: stock PairGranular does the lifecycle. pair_coeff builds
   stock's model from E e nu mu; restart files are stock's (the model and,
   by the history fix, the contacts), single() is stock's.
------------------------------------------------------------------------- */

PairGranularHMT::PairGranularHMT(LAMMPS *lmp) :
    PairGranular(lmp), kn(0.0), kt(0.0), damp_coeff(0.0), friction(0.0),
    kernel_isa(choose_kernel("auto", error)), kernel_logged(-1)
{
  // stock sets its global cutoff only in settings(), which read_restart does not call (its cutoff after a
  // restart is then undefined, 0 in practice: no neighbors): "none", the radii decide, as after settings()
  PairGranular::settings(0, nullptr);
}

void PairGranularHMT::settings(int narg, char **arg)
{
  kernel_isa = parse_style_args(narg, arg, error);
  PairGranular::settings(0, nullptr);    // no global cutoff: from the radii, as stock's default
}

void PairGranularHMT::coeff(int narg, char **arg)
{
  parse_material(narg, arg, lmp);    // the checks; stock's model keeps the values
  std::vector<std::string> words = {arg[0], arg[1], "hertz/material", arg[2], arg[3], arg[4], "tangential",
                                    "mindlin", "NULL", "1.0", arg[5], "damping", "tsuji"};
  std::vector<char *> args;
  for (auto &w : words) args.push_back(&w[0]);
  PairGranular::coeff(static_cast<int>(args.size()), args.data());
}

void PairGranularHMT::init_style()
{
  check_scene();

  // 4 Jul 2026's stock names its history fix NEIGH_HISTORY_GRANULAR<n>, n = the pair's instance number in
  // this process, and a restart's history is read back by a fix of the same ID only. After read_restart
  // and "pair_style granular/hmt" the pair is another instance than the one that wrote the file: take the
  // file's ID. 4 Feb 2025's ID is fixed: the file's history is checked only.
  char **id_slot = history_id_slot(this, 0);
  if (fix_history == nullptr) {
    const std::string id = restart_history(
        lmp, id_slot ? "^NEIGH_HISTORY_GRANULAR\\d+$" : "^NEIGH_HISTORY_GRANULAR$", SIZE_HISTORY);
    if (id_slot && !id.empty()) {
      delete[] *id_slot;
      *id_slot = utils::strdup(id);
    }
  }
  PairGranular::init_style();

  // the coefficients of stock's model (pair_coeff * *: one model for all type pairs)
  const auto model = models_list[types_indices[1][1]];
  const auto normal = model->normal_model;
  kn = hertz_kn(normal->get_emod(), normal->get_poiss());
  kt = model->tangential_model->get_k();
  friction = model->tangential_model->get_mu();
  damp_coeff = StockArithmetic::alpha(normal->get_damp());
}

#else

#include "neigh_request.h"

/* ----------------------------------------------------------------------
   29 Sep 2021: the style's own lifecycle, the same state as stock's there
   (history fix ID and layout), its own restart record (E, e, nu, mu)
------------------------------------------------------------------------- */

namespace {
// fix IDs of stock pair granular 29Sep2021 (see the header comment)
const char *const HISTORY_ID = "NEIGH_HISTORY_GRANULAR";
const char *const DUMMY_ID = "NEIGH_HISTORY_GRANULAR_DUMMY";
}    // namespace

PairGranularHMT::PairGranularHMT(LAMMPS *lmp) :
    Pair(lmp), kn(0.0), kt(0.0), damp_coeff(0.0), friction(0.0), kernel_isa(choose_kernel("auto", error)),
    kernel_logged(-1), youngs(0.0), restitution(0.0), poisson(0.0), maxrad(nullptr), fix_history(nullptr)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;

  // placeholder for the history fix, replaced in init_style(): keeps that fix at
  // the position of the pair_style command in the fix list (as stock does)
  modify->add_fix(std::string(DUMMY_ID) + " all DUMMY");
}

PairGranularHMT::~PairGranularHMT()
{
  const char *id = fix_history ? HISTORY_ID : DUMMY_ID;
  if (modify->find_fix(id) >= 0) modify->delete_fix(id);

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    delete[] maxrad;
  }
}

void PairGranularHMT::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  maxrad = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad[i] = 0.0;
}

void PairGranularHMT::settings(int narg, char **arg)
{
  kernel_isa = parse_style_args(narg, arg, error);
}

void PairGranularHMT::coeff(int narg, char **arg)
{
  const Material m = parse_material(narg, arg, lmp);
  if (!allocated) allocate();
  youngs = m.E;
  restitution = m.e;
  poisson = m.nu;
  friction = m.mu;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) setflag[i][j] = 1;
}

void PairGranularHMT::init_style()
{
  check_scene();

  // one material: the same coefficients for every pair, evaluated as stock does
  kn = hertz_kn(youngs, poisson);
  const double gi = 2.0 * (2.0 - poisson) * (1.0 + poisson) / youngs;
  kt = 8.0 * (1.0 / (gi + gi));
  damp_coeff = StockArithmetic::alpha(restitution);

  // radius-sized half list; contacts flagged for the history fix
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  // on the first init, the history fix takes the place of the dummy
  if (fix_history == nullptr) {
    restart_history(lmp, "^NEIGH_HISTORY_GRANULAR$", SIZE_HISTORY);
    fix_history = (FixNeighHistory *) modify->replace_fix(
        DUMMY_ID, std::string(HISTORY_ID) + " all NEIGH_HISTORY " + std::to_string(SIZE_HISTORY), 1);
    fix_history->pair = this;
  }
  const int ifix = modify->find_fix(HISTORY_ID);
  if (ifix < 0) error->all(FLERR, "Pair granular/hmt: could not find its fix {}", HISTORY_ID);
  fix_history = (FixNeighHistory *) modify->fix[ifix];

  // per-type largest radius, for the type-pair cutoffs (as stock)
  const int ntypes = atom->ntypes;
  auto onerad = new double[ntypes + 1];
  for (int i = 0; i <= ntypes; i++) onerad[i] = 0.0;
  const double *radius = atom->radius;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) onerad[type[i]] = MAX(onerad[type[i]], radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
  delete[] onerad;
}

double PairGranularHMT::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "Pair granular/hmt: pair_coeff * * E e nu mu is not set");

  // cutoff = largest contact distance of the two types; types without atoms
  // (yet) get the largest one of any types, so they do not shrink the bins
  if (maxrad[i] > 0.0 && maxrad[j] > 0.0) return maxrad[i] + maxrad[j];
  double cutmax = 0.0;
  for (int k = 1; k <= atom->ntypes; k++) cutmax = MAX(cutmax, 2.0 * maxrad[k]);
  return cutmax;
}

double PairGranularHMT::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

double PairGranularHMT::radii2cut(double r1, double r2)
{
  return r1 + r2;
}

// restart: the material (the history is written by the fix)
void PairGranularHMT::write_restart(FILE *fp)
{
  const double material[4] = {youngs, restitution, poisson, friction};
  fwrite(material, sizeof(double), 4, fp);
}

void PairGranularHMT::read_restart(FILE *fp)
{
  allocate();
  double material[4];
  if (comm->me == 0) utils::sfread(FLERR, material, sizeof(double), 4, fp, nullptr, error);
  MPI_Bcast(material, 4, MPI_DOUBLE, 0, world);
  youngs = material[0];
  restitution = material[1];
  poisson = material[2];
  friction = material[3];
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) setflag[i][j] = 1;
}

double PairGranularHMT::memory_usage()
{
  return (double) (atom->ntypes + 1) * sizeof(double);
}

#endif
