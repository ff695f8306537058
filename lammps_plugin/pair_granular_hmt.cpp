/* ----------------------------------------------------------------------
   pair granular/hmt

   Hertz normal force, Mindlin tangential force with contact history, Tsuji
   damping on both, Coulomb limit: paper Eqs. (3)-(4) for one material. The
   force on i from j, with overlap xi = r_i + r_j - |r_ij|, unit normal n from
   j to i, R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j), a = sqrt(R* xi):

     F_n   = kn a xi - eta v_n,              kn = 4/3 E/(2(1 - nu^2))
     eta   = alpha(e) sqrt(m* kn a)          (LAMMPS 29Sep2021 "tsuji")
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
   arithmetic of every retained term is done in the stock order, so forces,
   torques and history equal stock's bit for bit on the same neighbor list.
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
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

namespace {

// fix IDs shared with stock pair granular (see the header comment)
const char *const HISTORY_ID = "NEIGH_HISTORY_GRANULAR";
const char *const DUMMY_ID = "NEIGH_HISTORY_GRANULAR_DUMMY";

// threshold of the history frame update, relative to the Coulomb limit (stock's value)
constexpr double FRAME_EPS = 1.0e-10;

bool choose_avx2(LAMMPS_NS::Error *error);

// read access to the per-atom fix data a restart file left in Modify (protected there)
struct ModifyRestartInfo : public Modify {
  static char **Modify::*ids() { return &ModifyRestartInfo::id_restart_peratom; }
  static char **Modify::*styles() { return &ModifyRestartInfo::style_restart_peratom; }
  static int *Modify::*index() { return &ModifyRestartInfo::index_restart_peratom; }
  static int *Modify::*used() { return &ModifyRestartInfo::used_restart_peratom; }
};

}    // namespace

constexpr int PairGranularHMT::SIZE_HISTORY;

/* ---------------------------------------------------------------------- */

PairGranularHMT::PairGranularHMT(LAMMPS *lmp) :
    Pair(lmp), youngs(0.0), restitution(0.0), poisson(0.0), friction(0.0), kn(0.0), kt(0.0),
    damp_coeff(0.0), dt(update->dt), kernel_avx2(false), maxrad(nullptr), fix_history(nullptr)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;

  // placeholder for the history fix, replaced in init_style(): keeps that fix at
  // the position of the pair_style command in the fix list (as stock does)
  modify->add_fix(std::string(DUMMY_ID) + " all DUMMY");
}

/* ---------------------------------------------------------------------- */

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

/* ---------------------------------------------------------------------- */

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

/* ---------------------------------------------------------------------- */

void PairGranularHMT::settings(int narg, char ** /*arg*/)
{
  if (narg != 0) error->all(FLERR, "Illegal pair_style granular/hmt command: it takes no arguments");
}

/* ----------------------------------------------------------------------
   pair_coeff * * E e nu mu
------------------------------------------------------------------------- */

void PairGranularHMT::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR, "Illegal pair_coeff command for pair granular/hmt: expected 'pair_coeff * * E e nu mu' "
               "(one material for all types; the contact model is fixed: hertz/material, tangential "
               "mindlin NULL 1.0, damping tsuji)");

  if (!allocated) allocate();

  const int ntypes = atom->ntypes;
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, ntypes, jlo, jhi, error);
  if (ilo != 1 || ihi != ntypes || jlo != 1 || jhi != ntypes)
    error->all(FLERR, "Pair granular/hmt models one material for all atom types: use 'pair_coeff * * E e nu mu' "
               "(per-type coefficients need stock pair granular)");

  const double e_young = utils::numeric(FLERR, arg[2], false, lmp);
  const double e_rest = utils::numeric(FLERR, arg[3], false, lmp);
  const double nu = utils::numeric(FLERR, arg[4], false, lmp);
  const double mu = utils::numeric(FLERR, arg[5], false, lmp);
  if (!(e_young > 0.0)) error->all(FLERR, "Pair granular/hmt: Young's modulus E must be > 0");
  if (!(e_rest > 0.0 && e_rest <= 1.0))
    error->all(FLERR, "Pair granular/hmt: restitution coefficient e must be in (0, 1]");
  if (!(nu > -1.0 && nu <= 0.5)) error->all(FLERR, "Pair granular/hmt: Poisson's ratio must be in (-1, 0.5]");
  if (!(mu >= 0.0)) error->all(FLERR, "Pair granular/hmt: friction coefficient mu must be >= 0");

  youngs = e_young;
  restitution = e_rest;
  poisson = nu;
  friction = mu;

  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) setflag[i][j] = 1;
}

/* ----------------------------------------------------------------------
   checks, contact coefficients, neighbor request, history fix, cutoffs
------------------------------------------------------------------------- */

void PairGranularHMT::init_style()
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

  // one material: the same coefficients for every pair, evaluated as stock pair
  // granular does (same expressions, same order), so they are the same values
  {
    using MathSpecial::cube;
    using MathSpecial::powint;
    using MathSpecial::square;
    const double E = youngs, nu = poisson, cor = restitution;
    const double estar = 1.0 / ((1.0 - nu * nu) / E + (1.0 - nu * nu) / E);
    kn = 4.0 / 3.0 * estar;
    const double gi = 2.0 * (2.0 - nu) * (1.0 + nu) / E;
    kt = 8.0 * (1.0 / (gi + gi));
    damp_coeff = 1.2728 - 4.2783 * cor + 11.087 * square(cor) - 22.348 * cube(cor) +
        27.467 * powint(cor, 4) - 18.022 * powint(cor, 5) + 4.8218 * powint(cor, 6);
  }

  // radius-sized half list; contacts flagged for the history fix
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  dt = update->dt;

  const bool avx2 = choose_avx2(error);
  if (comm->me == 0 && (fix_history == nullptr || avx2 != kernel_avx2))
    utils::logmesg(lmp, "Pair granular/hmt: {} contact kernel\n", avx2 ? "AVX2" : "baseline");
  kernel_avx2 = avx2;

  // on the first init, the history fix takes the place of the dummy
  if (fix_history == nullptr) {
    check_restart_history();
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

/* ----------------------------------------------------------------------
   a restart file may carry contact history under this style's fix ID written
   by stock pair granular with another model (another number of values per
   contact): reading it would misplace every value, so refuse it
------------------------------------------------------------------------- */

void PairGranularHMT::check_restart_history()
{
  const int nstored = modify->nfix_restart_peratom;
  if (nstored == 0 || atom->extra == nullptr) return;
  char **ids = modify->*ModifyRestartInfo::ids();
  char **styles = modify->*ModifyRestartInfo::styles();
  const int *index = modify->*ModifyRestartInfo::index();
  const int *used = modify->*ModifyRestartInfo::used();

  int nth = -1;
  for (int k = 0; k < nstored; k++)
    if (!used[k] && strcmp(ids[k], HISTORY_ID) == 0 && strcmp(styles[k], "NEIGH_HISTORY") == 0) nth = index[k];
  if (nth < 0) return;

  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double *extra = atom->extra[i];
    int m = 0;
    for (int k = 0; k < nth; k++) m += static_cast<int>(extra[m]);
    const int length = static_cast<int>(extra[m]);
    const int npartner = static_cast<int>(extra[m + 1]);
    if (length != 2 + npartner * (SIZE_HISTORY + 1)) bad = 1;
  }
  int anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad)
    error->all(FLERR, "Pair granular/hmt: the restart file's contact history (fix {}) does not hold {} values "
               "per contact: it was written by pair granular with another contact model", HISTORY_ID,
               SIZE_HISTORY);
}

/* ---------------------------------------------------------------------- */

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
    const double r0 = radius[0], m0 = rmass[0];
    for (int i = 1; i < nall; i++)
      if (radius[i] != r0 || rmass[i] != m0) {
        identical = false;
        break;
      }
  }

  const bool update_history = !update->setupflag;
  const int key = (force->newton_pair ? 8 : 0) + (evflag ? 4 : 0) + (update_history ? 2 : 0) + (identical ? 1 : 0);
  switch (key) {
    case 0: eval<0, 0, 0, 0>(); break;
    case 1: eval<0, 0, 0, 1>(); break;
    case 2: eval<0, 0, 1, 0>(); break;
    case 3: eval<0, 0, 1, 1>(); break;
    case 4: eval<0, 1, 0, 0>(); break;
    case 5: eval<0, 1, 0, 1>(); break;
    case 6: eval<0, 1, 1, 0>(); break;
    case 7: eval<0, 1, 1, 1>(); break;
    case 8: eval<1, 0, 0, 0>(); break;
    case 9: eval<1, 0, 0, 1>(); break;
    case 10: eval<1, 0, 1, 0>(); break;
    case 11: eval<1, 0, 1, 1>(); break;
    case 12: eval<1, 1, 0, 0>(); break;
    case 13: eval<1, 1, 0, 1>(); break;
    case 14: eval<1, 1, 1, 0>(); break;
    default: eval<1, 1, 1, 1>(); break;
  }
}

/* ----------------------------------------------------------------------
   The inner loop, in three passes over batches of up to BATCH contacts:
     gather:  walk the neighbor lists, skip open pairs (zeroing a history
              that just opened), copy the inputs of touching pairs;
     kernel:  the contact law, branch-free over the batch so that the
              compiler can pair contacts in SIMD registers (sqrt and
              division are correctly rounded in vector form too);
     scatter: in the neighbor-list order, the Coulomb limit (rare branch),
              history store, and the sums into f and torque.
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
  double delx[BATCH], dely[BATCH], rsq[BATCH];
  double vr1[BATCH], vr2[BATCH], wr3[BATCH];
  double h0[BATCH], h1[BATCH];
  double radi[BATCH], radj[BATCH], mi[BATCH], mj[BATCH];    // unequal particles only
  // outputs of the kernel
  double nx[BATCH], ny[BATCH], delta[BATCH], fntot[BATCH], damp[BATCH];
  double vtr1[BATCH], vtr2[BATCH], fscrit[BATCH], k_t[BATCH];
  double fs1[BATCH], fs2[BATCH], fs[BATCH];
  // where each contact goes
  int i[BATCH], j[BATCH];
  double *history[BATCH];
};

struct ContactLaw {
  double kn, kt, damp_coeff, mu, dt;
  double radsum0, reff0, meff0;    // identical particles
};

// the contact law for contacts [0, n) of the batch
template <int HISTORY_UPDATE, int IDENTICAL>
HMT_ALWAYS_INLINE void contact_kernel_body(ContactBatch &__restrict b,
                                            const ContactLaw &law, const int n)
{
  const double kn = law.kn, kt = law.kt, dampc = law.damp_coeff, mu = law.mu, dt = law.dt;
  const double radsum0 = law.radsum0, reff0 = law.reff0, meff0 = law.meff0;

  for (int k = 0; k < n; k++) {
    const double r = sqrt(b.rsq[k]);
    const double rinv = 1.0 / r;
    const double nx = b.delx[k] * rinv;
    const double ny = b.dely[k] * rinv;
    const double vr1 = b.vr1[k], vr2 = b.vr2[k], wr3 = b.wr3[k];
    const double vnnr = vr1 * nx + vr2 * ny;

    double radsum, reff, meff;
    if (IDENTICAL) {
      radsum = radsum0;
      reff = reff0;
      meff = meff0;
    } else {
      radsum = b.radi[k] + b.radj[k];
      reff = b.radi[k] * b.radj[k] / radsum;
      meff = b.mi[k] * b.mj[k] / (b.mi[k] + b.mj[k]);
    }
    const double delta = radsum - r;
    const double a = sqrt(delta * reff);

    // Hertz + Tsuji normal force
    const double fne = kn * delta * a;
    const double damp = dampc * sqrt(meff * (kn * a));
    const double fntot = fne - damp * vnnr;

    // relative tangential velocity of the contact point (omega along z only)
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

    // Mindlin spring + damping (the Coulomb limit is applied in the scatter pass)
    const double fs1 = -k_t * h0 - damp * vtr1;
    const double fs2 = -k_t * h1 - damp * vtr2;

    b.nx[k] = nx;
    b.ny[k] = ny;
    b.delta[k] = delta;
    b.fntot[k] = fntot;
    b.damp[k] = damp;
    b.vtr1[k] = vtr1;
    b.vtr2[k] = vtr2;
    b.fscrit[k] = fscrit;
    b.k_t[k] = k_t;
    b.h0[k] = h0;
    b.h1[k] = h1;
    b.fs1[k] = fs1;
    b.fs2[k] = fs2;
    b.fs[k] = sqrt(fs1 * fs1 + fs2 * fs2);
  }
}

// the kernel compiled for the baseline ISA (SSE2: two contacts per vector) and, on x86-64 with
// GCC or Clang, also for AVX2 (four per vector), chosen at run time. AVX2 here does not bring FMA
// (and -ffp-contract=off forbids contraction anyway): the same correctly rounded operations.
template <int HISTORY_UPDATE, int IDENTICAL>
void contact_kernel_base(ContactBatch &b, const ContactLaw &law, const int n)
{
  contact_kernel_body<HISTORY_UPDATE, IDENTICAL>(b, law, n);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HMT_KERNEL_AVX2 1
template <int HISTORY_UPDATE, int IDENTICAL>
__attribute__((target("avx2"))) void contact_kernel_avx2(ContactBatch &b, const ContactLaw &law, const int n)
{
  contact_kernel_body<HISTORY_UPDATE, IDENTICAL>(b, law, n);
}

#endif

// kernel choice: AVX2 where the CPU has it, unless PAIR_GRANULAR_HMT_KERNEL=base (for checking
// that both kernels give the same bits)
bool choose_avx2(LAMMPS_NS::Error *error)
{
  const char *env = getenv("PAIR_GRANULAR_HMT_KERNEL");
  const std::string want = env ? env : "";
  if (!want.empty() && want != "base" && want != "avx2")
    error->all(FLERR, "PAIR_GRANULAR_HMT_KERNEL must be base or avx2, not '{}'", want);
#ifdef HMT_KERNEL_AVX2
  const bool has = __builtin_cpu_supports("avx2");
  if (want == "avx2" && !has) error->all(FLERR, "PAIR_GRANULAR_HMT_KERNEL=avx2, but this CPU has no AVX2");
  return has && want != "base";
#else
  if (want == "avx2") error->all(FLERR, "PAIR_GRANULAR_HMT_KERNEL=avx2, but the plugin has no AVX2 kernel");
  return false;
#endif
}

template <int HISTORY_UPDATE, int IDENTICAL>
void contact_kernel(ContactBatch &b, const ContactLaw &law, const int n, const bool avx2)
{
#ifdef HMT_KERNEL_AVX2
  if (avx2) {
    contact_kernel_avx2<HISTORY_UPDATE, IDENTICAL>(b, law, n);
    return;
  }
#endif
  (void) avx2;
  contact_kernel_base<HISTORY_UPDATE, IDENTICAL>(b, law, n);
}

}    // namespace

template <int NEWTON_PAIR, int EVFLAG, int HISTORY_UPDATE, int IDENTICAL> void PairGranularHMT::eval()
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
  law.dt = dt;
  // identical particles: the pair constants (stock's expressions, evaluated once)
  const double r0 = IDENTICAL ? radius[0] : 0.0, m0 = IDENTICAL ? rmass[0] : 0.0;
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
  const bool avx2 = kernel_avx2;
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
        b.rsq[n] = rsq;
        b.vr1[n] = vxi - v[3 * j];
        b.vr2[n] = vyi - v[3 * j + 1];
        b.wr3[n] = radi * wzi + radj * omega[3 * j + 2];
        b.h0[n] = history[0];
        b.h1[n] = history[1];
        if (!IDENTICAL) {
          b.radi[n] = radi;
          b.radj[n] = radj;
          b.mi[n] = rmass[i];
          b.mj[n] = rmass[j];
        }
        b.i[n] = i;
        b.j[n] = j;
        b.history[n] = history;
        n++;
      }
      if (n == BATCH) break;
    }
    if (n == 0) break;

    contact_kernel<HISTORY_UPDATE, IDENTICAL>(b, law, n, avx2);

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
      double h0 = b.h0[k], h1 = b.h1[k];
      double fs1 = b.fs1[k], fs2 = b.fs2[k];
      const double fs = b.fs[k], fscrit = b.fscrit[k];
      if (fs > fscrit) {
        // Coulomb limit: the displacement is reset to give F_t on the limit
        if (h0 * h0 + h1 * h1 != 0.0) {
          const double kinv = -1.0 / b.k_t[k];
          const double damp = b.damp[k];
          h0 = kinv * (fscrit * fs1 / fs + damp * b.vtr1[k]);
          h1 = kinv * (fscrit * fs2 / fs + damp * b.vtr2[k]);
          const double ratio = fscrit / fs;
          fs1 *= ratio;
          fs2 *= ratio;
        } else {
          fs1 = fs2 = 0.0;
        }
      }
      double *const history = b.history[k];
      history[0] = h0;
      history[1] = h1;

      const double nx = b.nx[k], ny = b.ny[k], fntot = b.fntot[k];
      const double fx = nx * fntot + fs1;
      const double fy = ny * fntot + fs2;
      const double tor3 = nx * fs2 - ny * fs1;
      const double half_delta = 0.5 * b.delta[k];
      const double radi = IDENTICAL ? r0 : b.radi[k];
      const double radj = IDENTICAL ? r0 : b.radj[k];

      fxi += fx;
      fyi += fy;
      tzi -= (radi - half_delta) * tor3;
      if (NEWTON_PAIR || j < nlocal) {
        f[3 * j] -= fx;
        f[3 * j + 1] -= fy;
        torque[3 * j + 2] -= (radj - half_delta) * tor3;
      }
      if (EVFLAG) ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, 0.0, 0.0, fx, fy, 0.0, b.delx[k], b.dely[k], 0.0);
    }
    f[3 * icur] = fxi;
    f[3 * icur + 1] = fyi;
    torque[3 * icur + 2] = tzi;
    n = 0;
  }
}

/* ---------------------------------------------------------------------- */

double PairGranularHMT::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

/* ---------------------------------------------------------------------- */

double PairGranularHMT::radii2cut(double r1, double r2)
{
  return r1 + r2;
}

/* ---------------------------------------------------------------------- */

void PairGranularHMT::reset_dt()
{
  dt = update->dt;
}

/* ----------------------------------------------------------------------
   restart: the material (the history is written by the fix)
------------------------------------------------------------------------- */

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

/* ---------------------------------------------------------------------- */

double PairGranularHMT::memory_usage()
{
  return (double) (atom->ntypes + 1) * sizeof(double);
}
