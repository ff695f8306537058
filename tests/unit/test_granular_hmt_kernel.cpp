// pair granular/hmt's contact kernel (lammps_plugin/pair_granular_hmt_kernel.h) against the stock contact law,
// without LAMMPS: random contacts (positions, velocities, angular velocities, radii, masses, history) go through
// every compiled kernel this CPU runs (each stock order, instruction set and flag combination) and through a
// plain per-contact implementation of stock pair granular's formula written here, in 3d with z = 0 and with
// stock's branches: hertz/material, damping tsuji, tangential mindlin NULL 1.0 mu (docs/force-law.md).
//
// Tolerance: none. The reference evaluates every operation in the order of the stock version it models, the
// kernel claims that order (x + 0 and x - (-y) steps aside, which are exact), and both are compiled without FMA
// contraction; so forces, torques and history must be equal, and are compared with ==. The frictionless kernel
// (mu = 0) is checked for the force only: there stock's tangential force and torque are +-0 and its history
// stays unread (docs/pair_granular_hmt.md). Exit status 0 on success, 1 with the first mismatches printed.

#include "pair_granular_hmt_kernel.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace LAMMPS_NS::GranularHMT;

namespace {

struct Vec {
  double x, y, z;
};
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec operator*(double s, Vec a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double len(Vec a) { return sqrt(dot(a, a)); }
Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

struct Particle {
  Vec x, v, omega;
  double radius, mass;
};

struct Material {
  double E, e, nu, mu, dt;
};

// stock's coefficients for one material: 4/3 E*, 8 G*, Tsuji's alpha(e)
double hertz_k(const Material &m)
{
  return 4.0 / 3.0 * (1.0 / ((1.0 - m.nu * m.nu) / m.E + (1.0 - m.nu * m.nu) / m.E));
}
double mindlin_k(const Material &m)
{
  const double g = 2.0 * (2.0 - m.nu) * (1.0 + m.nu) / m.E;
  return 8.0 * (1.0 / (g + g));
}
double tsuji_alpha(double e)
{
  const double c[7] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double sum = 0.0, p = 1.0;
  for (double ck : c) {
    sum += ck * p;
    p *= e;
  }
  return sum;
}

struct Outcome {
  Vec force_i;        // on i (j gets minus it)
  Vec dtorque_i;      // added to i's torque
  Vec dtorque_j;      // added to j's torque
  Vec history;        // after the step
};

// one contact of stock pair granular, as the stock version `order` evaluates it
Outcome stock_contact(StockOrder order, const Particle &pi, const Particle &pj, Vec history, bool history_update,
                      const Material &m, double kn, double kt, double alpha)
{
  const bool v2021 = order == StockOrder::lammps2021;
  const Vec d = pi.x - pj.x;
  const double radsum = pi.radius + pj.radius;
  const double r = sqrt(dot(d, d));
  const double rinv = 1.0 / r;
  const Vec n = rinv * d;
  const double reff = pi.radius * pj.radius / radsum;
  const double meff = pi.mass * pj.mass / (pi.mass + pj.mass);
  const double delta = radsum - r;
  const double a = sqrt(delta * reff);

  const Vec vr = pi.v - pj.v;
  const double vnnr = dot(vr, n);
  const Vec vt = vr - vnnr * n;
  const Vec wr = pi.radius * pi.omega + pj.radius * pj.omega;
  const Vec vtr = vt - cross(wr, n);

  // Hertz normal force and Tsuji damping: 29Sep2021 (kn xi) a and alpha sqrt(m* kn a); since 2023
  // (kn a) xi and alpha sqrt(m* F_n / xi)
  double fne, damp;
  if (v2021) {
    fne = kn * delta * a;
    damp = alpha * sqrt(meff * (kn * a));
  } else {
    fne = kn * a * delta;
    double q = 0.0;
    if (delta > 0.0) q = std::fmax(0.0, meff * fne / delta);
    damp = alpha * sqrt(q);
  }
  const double fntot = fne + (-damp * vnnr);

  // Mindlin with history and the Coulomb limit
  const double fscrit = m.mu * fabs(fntot);
  const double k_t = kt * a;
  Vec h = history;
  if (history_update) {
    const double rsht = dot(h, n);
    if (fabs(rsht) * k_t > 1.0e-10 * fscrit) {
      const double shrmag = len(h);
      h = h - rsht * n;
      const double prjmag = len(h);
      const double scale = prjmag > 0 ? shrmag / prjmag : 0.0;
      h = scale * h;
    }
    h = h + m.dt * vtr;
  }
  const Vec fdamp = (-damp) * vtr;
  Vec fs = (-k_t) * h + fdamp;
  const double magfs = len(fs);
  if (magfs > fscrit) {
    if (len(h) != 0.0) {
      if (v2021) {
        const Vec limited = {fscrit * fs.x / magfs, fscrit * fs.y / magfs, fscrit * fs.z / magfs};
        h = (-1.0 / k_t) * (limited + damp * vtr);
        fs = (fscrit / magfs) * fs;
      } else {
        const double ratio = order == StockOrder::lammps2025 ? fscrit * (1.0 / magfs) : fscrit / magfs;
        fs = ratio * fs;
        h = (-1.0 / k_t) * (fs - fdamp);
      }
    } else {
      fs = {0.0, 0.0, 0.0};
    }
  }

  Outcome out;
  out.force_i = fntot * n + fs;
  const Vec tor = cross(n, fs);
  out.dtorque_i = -1.0 * ((pi.radius - 0.5 * delta) * tor);
  out.dtorque_j = -1.0 * ((pj.radius - 0.5 * delta) * tor);
  out.history = h;
  return out;
}

/* ---------------------------------------------------------------------- */

struct Contact {
  Particle i, j;
  Vec history;
};

// a random touching pair in the plane, in the paper's units (d ~ 1 mm, E = 1 MPa, dt ~ 1e-5 s);
// history: zero, tangent, arbitrary (frame rotation), or large (sliding)
Contact random_contact(std::mt19937_64 &rng, bool identical)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto sym = [&](double scale) { return scale * (2.0 * u(rng) - 1.0); };
  Contact c;
  const double rho = 1000.0, pi = 3.14159265358979323846;
  c.i.radius = identical ? 0.5e-3 : 0.4e-3 + 0.2e-3 * u(rng);
  c.j.radius = identical ? 0.5e-3 : 0.4e-3 + 0.2e-3 * u(rng);
  for (Particle *p : {&c.i, &c.j}) p->mass = rho * 4.0 / 3.0 * pi * p->radius * p->radius * p->radius;
  const double angle = 2.0 * pi * u(rng);
  const double r = (c.i.radius + c.j.radius) * (1.0 - 0.02 * u(rng) - 1e-12);
  c.j.x = {sym(0.05), sym(0.05), 0.0};
  c.i.x = c.j.x + Vec{r * cos(angle), r * sin(angle), 0.0};
  c.i.v = {sym(0.1), sym(0.1), 0.0};
  c.j.v = {sym(0.1), sym(0.1), 0.0};
  c.i.omega = {0.0, 0.0, sym(300.0)};
  c.j.omega = {0.0, 0.0, sym(300.0)};
  const Vec n = (1.0 / r) * (c.i.x - c.j.x);
  const Vec t = {-n.y, n.x, 0.0};
  switch (rng() % 4) {
    case 0:
      c.history = {0.0, 0.0, 0.0};
      break;
    case 1:
      c.history = sym(1e-6) * t;
      break;
    case 2:
      c.history = {sym(1e-6), sym(1e-6), 0.0};
      break;
    default:
      c.history = {sym(1e-4), sym(1e-4), 0.0};
  }
  return c;
}

struct Failures {
  long checked = 0, failed = 0;
  void check(bool ok, const char *what, const char *variant, int k, double got, double want)
  {
    checked++;
    if (ok) return;
    if (failed++ < 10)
      std::printf("MISMATCH %s, %s, contact %d: kernel %a, stock %a\n", variant, what, k, got, want);
  }
};

const char *order_name(StockOrder order)
{
  return order == StockOrder::lammps2021 ? "2021" : order == StockOrder::lammps2025 ? "2025" : "2026";
}

}    // namespace

int main()
{
  const int ncontacts = 1000;    // 7 full batches and a partial one
  const Material materials[] = {{1.0e6, 0.48, 0.45, 0.1, 8.9e-6}, {1.0e6, 0.6, 0.3, 3e-3, 1e-6},
                                {2.0e7, 0.9, 0.2, 0.5, 5e-6}, {1.0e6, 0.48, 0.45, 0.0, 8.9e-6}};
  const StockOrder orders[] = {StockOrder::lammps2021, StockOrder::lammps2025, StockOrder::lammps2026};
  Failures failures;
  long kernels = 0, orders_apart = 0;

  for (Isa isa : {Isa::generic, Isa::avx2, Isa::avx512}) {
    if (!isa_on_cpu(isa)) {
      std::printf("%s kernel: %s, not tested\n", isa_name(isa), isa_built(isa) ? "not on this CPU" : "not built");
      continue;
    }
    for (StockOrder order : orders)
      for (const Material &m : materials)
        for (int flags = 0; flags < 4; flags++) {
          const bool history_update = flags & 1, identical = flags & 2, friction = m.mu != 0.0;
          const KernelVariant variant = {order, isa, history_update, identical, friction};
          const Kernel kernel = select_kernel(variant);
          char name[128];
          std::snprintf(name, sizeof name, "%s kernel, %s order, mu %g, history_update %d, identical %d",
                        isa_name(isa), order_name(order), m.mu, history_update, identical);
          if (kernel == nullptr) {
            std::printf("FAIL: no kernel for %s\n", name);
            return 1;
          }
          kernels++;

          std::mt19937_64 rng(12345 + flags);
          std::vector<Contact> contacts;
          for (int k = 0; k < ncontacts; k++) contacts.push_back(random_contact(rng, identical));

          ContactLaw law;
          law.kn = hertz_k(m);
          law.kt = mindlin_k(m);
          law.damp_coeff = tsuji_alpha(m.e);
          law.mu = m.mu;
          law.dt = m.dt;
          const double r0 = contacts[0].i.radius, m0 = contacts[0].i.mass;
          law.r0 = r0;
          law.radsum0 = r0 + r0;
          law.reff0 = r0 * r0 / law.radsum0;
          law.meff0 = m0 * m0 / (m0 + m0);

          for (int start = 0; start < ncontacts; start += BATCH) {
            const int n = ncontacts - start < BATCH ? ncontacts - start : BATCH;
            ContactBatch b;
            for (int k = 0; k < n; k++) {
              const Contact &c = contacts[start + k];
              // the inputs as the glue gathers them
              b.delx[k] = c.i.x.x - c.j.x.x;
              b.dely[k] = c.i.x.y - c.j.x.y;
              b.vr1[k] = c.i.v.x - c.j.v.x;
              b.vr2[k] = c.i.v.y - c.j.v.y;
              b.wr3[k] = c.i.radius * c.i.omega.z + c.j.radius * c.j.omega.z;
              b.h0[k] = c.history.x;
              b.h1[k] = c.history.y;
              b.radi[k] = c.i.radius;
              b.radj[k] = c.j.radius;
              b.mi[k] = c.i.mass;
              b.mj[k] = c.j.mass;
            }
            kernel(b, law, n);

            for (int k = 0; k < n; k++) {
              const Contact &c = contacts[start + k];
              const Outcome s = stock_contact(order, c.i, c.j, c.history, history_update, m, law.kn, law.kt,
                                              law.damp_coeff);
              const int id = start + k;
              // the planar claim: stock's z force and in-plane torques vanish
              failures.check(s.force_i.z == 0.0 && s.dtorque_i.x == 0.0 && s.dtorque_i.y == 0.0, "stock in 2d",
                             name, id, 0.0, s.force_i.z);
              failures.check(b.fx[k] == s.force_i.x, "fx", name, id, b.fx[k], s.force_i.x);
              failures.check(b.fy[k] == s.force_i.y, "fy", name, id, b.fy[k], s.force_i.y);
              if (friction) {
                // the glue subtracts ti, tj from the torques and stores h0, h1
                failures.check(-b.ti[k] == s.dtorque_i.z, "torque i", name, id, -b.ti[k], s.dtorque_i.z);
                failures.check(-b.tj[k] == s.dtorque_j.z, "torque j", name, id, -b.tj[k], s.dtorque_j.z);
                failures.check(b.h0[k] == s.history.x, "history x", name, id, b.h0[k], s.history.x);
                failures.check(b.h1[k] == s.history.y, "history y", name, id, b.h1[k], s.history.y);
              } else {
                failures.check(s.dtorque_i.z == 0.0 && s.dtorque_j.z == 0.0, "stock's torque at mu = 0", name, id,
                               0.0, s.dtorque_i.z);
              }
              // the test tells the orders apart: another version's order misses some of stock's bits
              if (order == StockOrder::lammps2026) {
                const Outcome other = stock_contact(StockOrder::lammps2021, c.i, c.j, c.history, history_update, m,
                                                    law.kn, law.kt, law.damp_coeff);
                if (other.force_i.x != s.force_i.x || other.force_i.y != s.force_i.y) orders_apart++;
              }
            }
          }
        }
  }

  std::printf("%ld kernels, %ld comparisons, %ld failed; %ld contacts where the 2021 and 2026 orders differ\n",
              kernels, failures.checked, failures.failed, orders_apart);
  if (orders_apart == 0) {
    std::printf("FAIL: the 2021 and 2026 orders never differ: the test cannot see a wrong order\n");
    return 1;
  }
  return failures.failed == 0 && kernels > 0 ? 0 : 1;
}
