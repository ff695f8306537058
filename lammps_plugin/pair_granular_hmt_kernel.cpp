/* ----------------------------------------------------------------------
   pair granular/hmt: the contact kernel's instantiations, one per stock
   order, instruction set and flag combination. The only file compiled with
   -fno-math-errno -fno-trapping-math -ffp-contract=off (CMakeLists.txt):
   sqrt without errno and no FP traps let the loop vectorise; none of these
   changes a value (no reassociation, no FMA contraction), so the results
   stay stock's bits. No LAMMPS include: the unit test links this file too.
------------------------------------------------------------------------- */

#include "pair_granular_hmt_kernel.h"

namespace LAMMPS_NS {
namespace GranularHMT {

namespace {

template <class Arith, bool H, bool I, bool F> void kernel_generic(ContactBatch &b, const ContactLaw &law, int n)
{
  contact_kernel_body<Arith, H, I, F>(b, law, n);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HMT_KERNEL_X86 1
template <class Arith, bool H, bool I, bool F>
__attribute__((target("avx2"))) void kernel_avx2(ContactBatch &b, const ContactLaw &law, int n)
{
  contact_kernel_body<Arith, H, I, F>(b, law, n);
}

template <class Arith, bool H, bool I, bool F>
__attribute__((target("avx512f,prefer-vector-width=512"))) void kernel_avx512(ContactBatch &b,
                                                                            const ContactLaw &law, int n)
{
  contact_kernel_body<Arith, H, I, F>(b, law, n);
}
#endif

template <class Arith> Kernel select_for(const KernelVariant &v)
{
  Kernel kernel = nullptr;
  with_flags(
      [&](auto history_update, auto identical, auto friction) {
        constexpr bool H = decltype(history_update)::value, I = decltype(identical)::value,
                       F = decltype(friction)::value;
        switch (v.isa) {
#ifdef HMT_KERNEL_X86
          case Isa::avx512:
            kernel = &kernel_avx512<Arith, H, I, F>;
            break;
          case Isa::avx2:
            kernel = &kernel_avx2<Arith, H, I, F>;
            break;
#endif
          default:
            kernel = &kernel_generic<Arith, H, I, F>;
        }
      },
      v.history_update, v.identical, v.friction);
  return kernel;
}

}    // namespace

Kernel select_kernel(const KernelVariant &variant)
{
  if (!isa_built(variant.isa)) return nullptr;
  switch (variant.order) {
    case StockOrder::lammps2021:
      return select_for<StockArithmetic2021>(variant);
    case StockOrder::lammps2025:
      return select_for<StockArithmetic2025>(variant);
    case StockOrder::lammps2026:
      return select_for<StockArithmetic2026>(variant);
  }
  return nullptr;
}

const char *isa_name(Isa isa)
{
  switch (isa) {
    case Isa::avx512:
      return "AVX-512";
    case Isa::avx2:
      return "AVX2";
    case Isa::generic:
      break;
  }
  return "generic";
}

bool isa_built(Isa isa)
{
#ifdef HMT_KERNEL_X86
  (void) isa;
  return true;
#else
  return isa == Isa::generic;
#endif
}

bool isa_on_cpu(Isa isa)
{
#ifdef HMT_KERNEL_X86
  if (isa == Isa::avx512) return __builtin_cpu_supports("avx512f");
  if (isa == Isa::avx2) return __builtin_cpu_supports("avx2");
#endif
  return isa == Isa::generic;
}

}    // namespace GranularHMT
}    // namespace LAMMPS_NS
