#pragma once
// DDS-Security for a participant (docs/security.md): the files of one enclave of a keystore laid
// out as ROS 2's SROS2 does (DIR/enclaves/<name>/...), checked before Fast DDS sees them so that
// a missing, unsigned or tampered file is one clear line rather than a participant that never
// appears.

#include <string>

namespace levyswarm::bus {

/// Absolute paths of one participant's security files.
struct EnclaveFiles {
  std::string identity_ca;      ///< identity_ca.cert.pem: the CA that signed every identity
  std::string certificate;      ///< cert.pem: this participant's identity (CN=<name>)
  std::string private_key;      ///< key.pem
  std::string permissions_ca;   ///< permissions_ca.cert.pem: the CA that signed the XML below
  std::string governance;       ///< governance.p7s: S/MIME-signed domain rules
  std::string permissions;      ///< permissions.p7s: S/MIME-signed grants of this participant
};

/// The keystore folder: security_dir if not empty, else $LEVYSWARM_SECURITY, else "" (off).
std::string resolve_security_dir(const std::string& security_dir);

/// The files of enclave `name` in keystore dir, each verified: present, the certificate signed
/// by the identity CA, governance and permissions signed by the permissions CA (S/MIME).
/// Throws BusError with one line naming the file and what is wrong.
EnclaveFiles check_enclave(const std::string& dir, const std::string& name);

}  // namespace levyswarm::bus
