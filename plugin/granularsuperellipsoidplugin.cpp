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

// granularsuperellipsoidplugin.so, the file "plugin load" opens. LAMMPS' loader only notes a
// version difference and goes on, and a file that fails to open (a symbol of another version
// missing) is only a line in the log: the input then runs on, with LAMMPS' own built-in style
// of the same name where there is one. So this file depends on nothing of the host but its C
// library interface and Error::all (stable across the versions that have superellipsoids),
// opens in any of them, and stops the input with an error unless the host is the LAMMPS
// version the styles were compiled for and has the packages they need. Only then does it open
// the styles (in this file's folder: PLUGIN_ALL_STYLES_LIBRARY with every style if the host has
// the optional packages, else PLUGIN_STYLES_LIBRARY) and register them.

#include "error.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "library.h"
#include "version.h"

#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <sstream>
#include <string>

#ifndef PLUGIN_BUILT_FOR_VERSION
#define PLUGIN_BUILT_FOR_VERSION LAMMPS_VERSION
#endif

using LAMMPS_NS::LAMMPS;

namespace {

// the styles library: opened at the first load, closed when LAMMPS closes this file (after
// "plugin unload" of every style, or at exit), so that no code of a style outlives its entry
void *styles_library = nullptr;
__attribute__((destructor)) void close_styles_library()
{
  if (styles_library) dlclose(styles_library);
}

// this file as the dynamic linker opened it, links resolved (the styles library lies next to
// the real file, not next to a link to it)
std::string this_file()
{
  Dl_info info;
  if (dladdr(reinterpret_cast<void *>(&lammpsplugin_init), &info) && info.dli_fname) {
    char *real = realpath(info.dli_fname, nullptr);
    std::string path = real ? real : info.dli_fname;
    free(real);
    return path;
  }
  return "granularsuperellipsoidplugin.so";
}

std::string folder_of(const std::string &path)
{
  const auto slash = path.rfind('/');
  return (slash == std::string::npos) ? std::string(".") : path.substr(0, slash);
}

std::string name_of(const std::string &path)
{
  const auto slash = path.rfind('/');
  return (slash == std::string::npos) ? path : path.substr(slash + 1);
}

// the packages of a list (space separated) the host lacks, space separated
std::string missing_packages(const char *list)
{
  std::istringstream needed(list);
  std::string package, missing;
  while (needed >> package)
    if (!lammps_config_has_package(package.c_str()))
      missing += (missing.empty() ? "" : " ") + package;
  return missing;
}

// every rank loads the plugin, so every rank stops here (Error::all is collective)
[[noreturn]] void refuse(LAMMPS *lmp, const std::string &message)
{
  lmp->error->all(FLERR, message);
}

}    // namespace

extern "C" __attribute__((visibility("default"))) void lammpsplugin_init(void *lmpptr, void *handle,
                                                                         void *regfunc)
{
  auto *lmp = static_cast<LAMMPS *>(lmpptr);
  const std::string file = this_file();
  const std::string name = name_of(file);

  const char *host = static_cast<const char *>(lammps_extract_global(lmp, "lammps_version"));
  const std::string host_version = host ? host : "(unknown)";
  if (host_version != PLUGIN_BUILT_FOR_VERSION)
    refuse(lmp,
           name +
               " was built against the headers of LAMMPS " PLUGIN_BUILT_FOR_VERSION
               " and cannot be loaded into LAMMPS " +
               host_version + ": build it again against the LAMMPS " + host_version +
               " source (doc/using-with-your-lammps.md)");

  const std::string missing = missing_packages(PLUGIN_HOST_PACKAGES);
  if (!missing.empty())
    refuse(lmp,
           name + " needs a LAMMPS with the packages " PLUGIN_HOST_PACKAGES "; this one has no " +
               missing +
               " (lmp -h lists its packages; build LAMMPS with -D PKG_<NAME>=on for each)");

  // every style with the optional packages (OPENMP: the /omp variants), else those that need
  // only the required ones
  const bool all =
      PLUGIN_ALL_STYLES_LIBRARY[0] && missing_packages(PLUGIN_OPTIONAL_PACKAGES).empty();
  const std::string styles_file =
      folder_of(file) + "/" + (all ? PLUGIN_ALL_STYLES_LIBRARY : PLUGIN_STYLES_LIBRARY);
  if (!styles_library) {
    dlerror();
    // local: our symbols never resolve anyone else's
    styles_library = dlopen(styles_file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!styles_library) {
      const char *why = dlerror();
      refuse(lmp, name + " could not open its styles, " + styles_file + ": " + (why ? why : "?"));
    }
  }
  using RegisterFunction = void (*)(void *, void *, void *);
  auto *register_styles = reinterpret_cast<RegisterFunction>(
      dlsym(styles_library, "granularsuperellipsoid_register_styles"));
  if (!register_styles)
    refuse(lmp, styles_file + " has no function granularsuperellipsoid_register_styles()");

  register_styles(lmpptr, handle, regfunc);
}
