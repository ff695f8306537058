/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hmt: the contact kernel, without LAMMPS. The glue
   (pair_granular_hmt.cpp) gathers the touching pairs of the neighbor list
   into a ContactBatch, a kernel computes the contact law on the batch, the
   glue scatters forces, torques and history back. The kernel is compiled in
   pair_granular_hmt_kernel.cpp (one copy per instruction set) and unit-tested
   against the stock formula by tests/unit/test_granular_hmt_kernel.cpp.

   Per contact the operations are those of stock pair granular in its order
   (StockArithmetic*), with the z terms left out: in 2d they are exact zeros
   there (x + 0 = x), so the results are stock's bits.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRANULAR_HMT_KERNEL_H
#define LMP_PAIR_GRANULAR_HMT_KERNEL_H

#include <cmath>
#include <type_traits>

namespace LAMMPS_NS {
namespace GranularHMT {

// contacts per batch: fills SIMD registers, and the batch stays in L1
constexpr int BATCH = 128;

// threshold of the history frame update, relative to the Coulomb limit (stock's value)
constexpr double FRAME_EPS = 1.0e-10;

struct ContactBatch {
  // inputs (delx, dely: x_i - x_j; vr: v_i - v_j; wr3 = r_i omega_i + r_j omega_j, z components)
  double delx[BATCH], dely[BATCH];
  double vr1[BATCH], vr2[BATCH], wr3[BATCH];
  double h0[BATCH], h1[BATCH];                              // the displacement, updated in place
  double radi[BATCH], radj[BATCH], mi[BATCH], mj[BATCH];    // unequal particles only
  // outputs: the force on i and the torques on i and j (ti, tj: to be subtracted)
  double fx[BATCH], fy[BATCH], ti[BATCH], tj[BATCH];
  // where each contact goes (filled and read by the glue only)
  int i[BATCH], j[BATCH];
  double *history[BATCH];
};

struct ContactLaw {
  double kn;            // 4/3 E*: F_n = kn a xi
  double kt;            // 8 G*: k_t = kt a
  double damp_coeff;    // Tsuji's alpha(e)
  double mu, dt;
  double r0, radsum0, reff0, meff0;    // identical particles: r, 2r, R*, m*
};

/* ----------------------------------------------------------------------
   The terms whose operation order differs between stock versions: 29 Sep
   2021's pair granular, the 2023 rewrite (GranularModel and sub-models;
   tested: 4 Feb 2025) and that rewrite after its synchronized-Verlet rework
   (tested: 4 Jul 2026). Same mathematics, other roundings.
------------------------------------------------------------------------- */

struct StockArithmetic2021 {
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

struct StockArithmetic2025 {
  // Hertz force k a xi, as (k a) xi
  static inline double hertz(double kn, double a, double delta) { return kn * a * delta; }
  // eta = alpha sqrt(m* F_n / xi), zero for xi <= 0 (r rounded up to r_i + r_j)
  static inline double eta(double alpha, double meff, double /*kn*/, double /*a*/, double fne, double delta)
  {
    const double q = meff * fne / ((delta > 0.0) ? delta : 1.0);
    return alpha * sqrt((delta > 0.0) ? ((0.0 > q) ? 0.0 : q) : 0.0);
  }
  // Coulomb limit: F_t scaled onto the limit first (by fscrit * (1 / |F_t|)), then s = -(F_t + eta v_t)/k_t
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

// after the synchronized-Verlet rework the ratio is fscrit / |F_t|
struct StockArithmetic2026 : StockArithmetic2025 {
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

enum class StockOrder { lammps2021, lammps2025, lammps2026 };

/* ----------------------------------------------------------------------
   The contact law for contacts [0, n) of the batch, up to the terms the
   scatter sums, branch-free so that the compiler pairs contacts in SIMD
   registers: where stock branches, both outcomes are computed and stock's
   is selected (the same value as the branch taken).
   HISTORY_UPDATE: rotate and advance the displacement (not during setup);
   IDENTICAL: r, R*, m* from the law; FRICTION: mu > 0 (at mu = 0 stock's
   tangential force and torque are +-0: only the normal force is computed).
------------------------------------------------------------------------- */

#if defined(__GNUC__) || defined(__clang__)
#define HMT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define HMT_ALWAYS_INLINE inline
#endif

template <class Arith, bool HISTORY_UPDATE, bool IDENTICAL, bool FRICTION>
HMT_ALWAYS_INLINE void contact_kernel_body(ContactBatch &__restrict b, const ContactLaw &law, const int n)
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
    const double fne = Arith::hertz(kn, a, delta);
    const double damp = Arith::eta(dampc, meff, kn, a, fne, delta);
    const double fntot = fne - damp * vnnr;
    if (!FRICTION) {
      b.fx[k] = nx * fntot;
      b.fy[k] = ny * fntot;
      continue;
    }

    // relative tangential velocity of the contact point (omega along z only)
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
    // displacement); selected, not branched: which contacts slide is not predictable at small mu
    double slid1 = fs1, slid2 = fs2, slid_h0, slid_h1;
    Arith::slide(fscrit, fs, -1.0 / k_t, damp, vtr1, vtr2, slid1, slid2, slid_h0, slid_h1);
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

/* ----------------------------------------------------------------------
   The compiled kernels (pair_granular_hmt_kernel.cpp): for the baseline
   instruction set (SSE2 on x86-64: 2 contacts per vector) and, on x86-64
   with GCC or Clang, AVX2 (4) and AVX-512 (8). The same correctly rounded
   operations in each (no FMA contraction), so the same bits.
------------------------------------------------------------------------- */

enum class Isa { generic, avx2, avx512 };

const char *isa_name(Isa isa);
bool isa_built(Isa isa);     // compiled into this build
bool isa_on_cpu(Isa isa);    // and this CPU runs it (false where not built)

struct KernelVariant {
  StockOrder order;
  Isa isa;
  bool history_update, identical, friction;    // the template flags of contact_kernel_body
};

using Kernel = void (*)(ContactBatch &, const ContactLaw &, int);
Kernel select_kernel(const KernelVariant &variant);

/* ----------------------------------------------------------------------
   with_flags(f, b1, ..., bn) calls f(std::bool_constant<b1>{}, ...) for
   run-time bools: one instantiation of f per combination, so that a
   templated loop is chosen by named flags rather than a packed table.
------------------------------------------------------------------------- */

template <class F> void with_flags(F &&f)
{
  f();
}

template <class F, class... Bools> void with_flags(F &&f, bool first, Bools... rest)
{
  if (first)
    with_flags([&](auto... later) { f(std::true_type{}, later...); }, rest...);
  else
    with_flags([&](auto... later) { f(std::false_type{}, later...); }, rest...);
}

}    // namespace GranularHMT
}    // namespace LAMMPS_NS

#endif
