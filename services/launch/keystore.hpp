// The DDS-Security keystore of a secured launch (`security: {mode: required}`), made or checked
// by uuv_launch before it starts any service, with the uuv_keys command line.
#pragma once

#include <string>
#include <vector>

#include "uuv/config/launch_config.hpp"

namespace uuv::launch {

/// What prepare_keystore did; `error` is empty when the keystore is usable.
struct KeystoreReport {
  std::vector<std::string> log;               ///< lines for the launch's log, in order
  std::vector<std::string> without_identity;  ///< launch services the keystore's policy omits
  std::string error;                          ///< "ORIGIN: KEYSTORE: ..." on failure
};

/// Makes `spec.security_dir` with `uuv_keys init` + `uuv_keys add --all` when it is not a
/// keystore yet and `spec.create_keystore` is set, issues the missing identities of the
/// launch's services that the keystore's policy names (create only), then runs
/// `uuv_keys check` on those services. `keys_exe` is the uuv_keys program; `origin` says where
/// the keystore was given ("FILE:LINE: security.keystore", "--keystore") and starts `error`.
KeystoreReport prepare_keystore(const config::LaunchSpec& spec, const std::string& keys_exe,
                                const std::string& origin);

}  // namespace uuv::launch
