// Where the tools and services find their default data files (vehicle, DDS profiles, ...):
// relative to the RUNNING executable, never to the source or build tree it was compiled in.
//
//   <exe_dir>/../share/uuv/<relative>     e.g. build/bin/uuv_goal -> build/share/uuv/...
//                                              /usr/local/bin/uuv_goal -> /usr/local/share/uuv/...
//
// The build copies configs/ to <build>/share/uuv (target uuv_share) and `cmake --install`
// puts it in <prefix>/share/uuv, so a moved build tree or an installation finds its own copy.
#pragma once

#include <string>

namespace uuv::config {

/// Directory of the running executable (resolved from /proc/self/exe); "" if unknown.
std::string executable_dir();

/// The data directory of the running executable: <exe_dir>/../share/uuv (normalised, may
/// not exist); "" if the executable's location is unknown.
std::string data_dir();

/// The default file `relative` (e.g. "vehicles/seamor.yaml") in data_dir(). Returns its
/// path when it is a readable file; otherwise "" and `why` names the option to pass:
///   "no --vehicle given and its default /x/share/uuv/vehicles/seamor.yaml does not exist
///    (data files are looked up in <exe_dir>/../share/uuv); pass --vehicle FILE"
std::string default_file(const std::string& relative, const std::string& option, std::string& why);

/// When `path` is empty, sets it to default_file(relative, option, why). False (with `why`)
/// when it stays empty. The services' one call per default:
///   if (!config::resolve_default(ctx.vehicle_file, "vehicles/seamor.yaml", "--vehicle", why)) exit
///   2
bool resolve_default(std::string& path, const std::string& relative, const std::string& option,
                     std::string& why);

/// For --help texts: "<data_dir>/<relative>" (or "<exe_dir>/../share/uuv/<relative>").
std::string default_file_hint(const std::string& relative);

}  // namespace uuv::config
