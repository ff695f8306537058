/* -*- c++ -*- ----------------------------------------------------------
   What differs between the LAMMPS versions the plugin builds against, in
   one place: 29 Sep 2021 (the last stable release with the old interfaces)
   and the releases after the 2022 interface changes (tested: 4 Feb 2025, 4 Jul 2026).
   DISLOCATION_LAMMPS_VERSION (YYYYMMDD) is set by CMakeLists.txt from the
   LAMMPS tree's src/version.h. pair granular/hmt's lifecycle, which follows
   stock pair granular's 2023 rewrite, is one file per generation instead
   (lammps_plugin/granular_2021/, granular_2023/; CMakeLists.txt picks it).
------------------------------------------------------------------------- */

#ifndef LMP_DISLOCATION_LAMMPS_COMPAT_H
#define LMP_DISLOCATION_LAMMPS_COMPAT_H

#ifndef DISLOCATION_LAMMPS_VERSION
#error "DISLOCATION_LAMMPS_VERSION (YYYYMMDD) is not defined: build the plugin with its CMakeLists.txt"
#endif

#include "comm.h"
#include "neigh_request.h"

#include <string>

#if DISLOCATION_LAMMPS_VERSION < 20220101
#include "fix_store.h"
#else
#include "fix_store_global.h"
#endif

namespace LAMMPS_NS {
namespace Compat {

#if DISLOCATION_LAMMPS_VERSION < 20220101

// fix STORE with the "global" flavour: a global nrow x ncol array kept in restart files
using FixStoreGlobal = FixStore;
inline std::string store_global_style(int nrow, int ncol)
{
  return "STORE global " + std::to_string(nrow) + " " + std::to_string(ncol);
}

inline void reverse_comm(Comm *comm, Fix *fix, int size) { comm->reverse_comm_fix(fix, size); }
inline void reverse_comm(Comm *comm, Compute *compute) { comm->reverse_comm_compute(compute); }

// 1 if the request asked for a list with cutoffs set by the particle radii
inline int request_size(const NeighRequest *request) { return request->size; }

#else

using FixStoreGlobal = LAMMPS_NS::FixStoreGlobal;
inline std::string store_global_style(int nrow, int ncol)
{
  return "STORE/GLOBAL " + std::to_string(nrow) + " " + std::to_string(ncol);
}

inline void reverse_comm(Comm *comm, Fix *fix, int size) { comm->reverse_comm(fix, size); }
inline void reverse_comm(Comm *comm, Compute *compute) { comm->reverse_comm(compute); }

inline int request_size(const NeighRequest *request) { return request->get_size(); }

#endif

}    // namespace Compat
}    // namespace LAMMPS_NS

#endif
