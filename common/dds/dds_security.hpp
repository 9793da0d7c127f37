#pragma once
// DDS Security 1.1 files of one participant (a focusdepth-pki folder: deploy/security/focusdepth-pki) and the
// checks made before Fast DDS sees them. Fast DDS's own answer to a bad file is a null participant and a log
// line; ours names the file and what is wrong with it, so a service stops at start-up with exit 2.
#include <string>

#include "config/config_error.hpp"
#include "dds/dds_settings.hpp"

namespace focusdepth {

// A security file or grant that cannot be used: bad input of the deployment (exit 2), not a DDS fault.
class DdsSecurityError : public InputError {
 public:
  using InputError::InputError;
};

struct SecurityFiles {
  std::string identity;        // the certificate's CN and the permissions' grant
  std::string identity_ca;     // DIR/identity_ca.pem
  std::string certificate;     // DIR/identities/NAME/cert.pem
  std::string private_key;     // DIR/identities/NAME/key.pem
  std::string permissions_ca;  // DIR/permissions_ca.pem
  std::string governance;      // DIR/governance.p7s
  std::string permissions;     // DIR/identities/NAME/permissions.p7s

  // The files of `identity` (security.identity when set, else `participant_name`) under security.dir.
  static SecurityFiles of(const DdsSecurity& security, const std::string& participant_name);
};

// Throws DdsSecurityError naming the first file that is missing or unreadable, not a PEM certificate or key, a
// certificate expired or not yet valid or not issued by the identity CA, a key not the certificate's, or a
// governance/permissions document whose S/MIME signature does not verify against the permissions CA.
void check_security_files(const SecurityFiles& files);

}  // namespace focusdepth
