/* ----------------------------------------------------------------------
   pair granular/hmt's lifecycle since stock pair granular's 2023 rewrite
   (see the header)
------------------------------------------------------------------------- */

#include "pair_granular_hmt_base.h"

#include "GRANULAR/gran_sub_mod_normal.h"
#include "GRANULAR/gran_sub_mod_tangential.h"
#include "GRANULAR/granular_model.h"
#include "math_special.h"

#include <cstdio>
#include <type_traits>
#include <vector>

using namespace LAMMPS_NS;

namespace {
// Tsuji's damping coefficient alpha(e) (Tsuji et al. 1992 fit), summed as stock does since 2023
double tsuji_alpha(double e)
{
  using MathSpecial::cube;
  using MathSpecial::powint;
  using MathSpecial::square;
  double alpha = 1.2728 - 4.2783 * e + 11.087 * square(e);
  alpha += -22.348 * cube(e) + 27.467 * powint(e, 4);
  alpha += -18.022 * powint(e, 5) + 4.8218 * powint(e, 6);
  return alpha;
}

// 1 where stock's tangential sub-models have the synchronized-Verlet rework (a GranularModel member
// synchronized_verlet: 4 Jul 2026, not 4 Feb 2025); with it Mindlin's Coulomb limit scales F_t by
// fscrit / |F_t|, before it by fscrit * (1 / |F_t|). A feature test, not a date.
template <class G, class = void> struct has_synchronized_verlet : std::false_type {};
template <class G>
struct has_synchronized_verlet<G, std::void_t<decltype(std::declval<G &>().synchronized_verlet)>> :
    std::true_type {};

// a double as text that utils::numeric reads back to the same value
std::string exact_text(double x)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}
}    // namespace

PairGranularHMTBase::PairGranularHMTBase(LAMMPS *lmp) :
    PairGranular(lmp), kn(0.0), kt(0.0), damp_coeff(0.0), friction(0.0)
{
  // stock sets its global cutoff only in settings(), which read_restart does not call (its cutoff after a
  // restart is then undefined, 0 in practice: no neighbors): "none", the radii decide, as after settings()
  PairGranular::settings(0, nullptr);
}

GranularHMT::StockOrder PairGranularHMTBase::stock_order()
{
  return has_synchronized_verlet<Granular_NS::GranularModel>::value ? GranularHMT::StockOrder::lammps2026
                                                                     : GranularHMT::StockOrder::lammps2025;
}

const char *PairGranularHMTBase::history_id_pattern()
{
  return history_id_slot(this, 0) ? "^NEIGH_HISTORY_GRANULAR\\d+$" : "^NEIGH_HISTORY_GRANULAR$";
}

void PairGranularHMTBase::settings_lifecycle()
{
  PairGranular::settings(0, nullptr);    // no global cutoff: from the radii, as stock's default
}

// stock's model for all type pairs: hertz/material E e nu tangential mindlin NULL 1.0 mu damping tsuji
void PairGranularHMTBase::set_material(double E, double e, double nu, double mu)
{
  std::vector<std::string> words = {"*", "*", "hertz/material", exact_text(E), exact_text(e), exact_text(nu),
                                    "tangential", "mindlin", "NULL", "1.0", exact_text(mu), "damping", "tsuji"};
  std::vector<char *> args;
  for (auto &w : words) args.push_back(&w[0]);
  PairGranular::coeff(static_cast<int>(args.size()), args.data());
}

void PairGranularHMTBase::init_lifecycle(const std::string &restart_id)
{
  // 4 Jul 2026's stock names its history fix NEIGH_HISTORY_GRANULAR<n>, n = the pair's instance number in
  // this process, and a restart's history is read back by a fix of the same ID only. After read_restart
  // and "pair_style granular/hmt" the pair is another instance than the one that wrote the file: take the
  // file's ID. 4 Feb 2025's ID is fixed.
  char **id_slot = history_id_slot(this, 0);
  if (id_slot && !restart_id.empty()) {
    delete[] *id_slot;
    *id_slot = utils::strdup(restart_id);
  }
  PairGranular::init_style();

  // the coefficients of stock's model (pair_coeff * *: one model for all type pairs)
  const auto model = models_list[types_indices[1][1]];
  const auto normal = model->normal_model;
  const double E = normal->get_emod(), nu = normal->get_poiss();
  kn = 4.0 / 3.0 * (1.0 / ((1.0 - nu * nu) / E + (1.0 - nu * nu) / E));
  kt = model->tangential_model->get_k();
  friction = model->tangential_model->get_mu();
  damp_coeff = tsuji_alpha(normal->get_damp());
}
