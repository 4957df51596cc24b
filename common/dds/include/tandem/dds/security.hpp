#pragma once
/// @file security.hpp
/// DDS-Security (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) for a Tandem participant,
/// from the material that deploy/security/make_security.sh writes.
///
/// Security directory layout (one directory per deployment; each host needs the shared files and the
/// folder of the role(s) it runs, never `private/`):
/// @code
///   DIR/identity_ca.pem        CA certificate that signs every identity          (shared)
///   DIR/permissions_ca.pem     CA certificate that signs governance/permissions  (shared)
///   DIR/governance.p7s         signed governance document                        (shared)
///   DIR/ROLE/cert.pem          the role's identity certificate
///   DIR/ROLE/key.pem           the role's private key (mode 0600)
///   DIR/ROLE/permissions.p7s   the role's signed permissions
///   DIR/private/               CA private key: stays on the machine that made the material
/// @endcode
/// ROLE is one of base_uav, tool_uav, cable_sim, ground_station (or an extra test identity).
///
/// Depends on Fast DDS headers and the standard library only.
#include <filesystem>
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace tandem::dds {

/// The files of `role` in `security_dir`, in the order validate_security_dir checks them.
std::vector<std::filesystem::path> security_files(const std::filesystem::path& security_dir,
                                                  const std::string& role);

/// Checks that every file add_security_properties needs exists, is a regular readable non-empty file.
/// Returns "" when the directory is usable, else one message naming the first missing or unreadable
/// file and the command that makes it (e.g. "security: missing DIR/base_uav/cert.pem (identity
/// certificate of base_uav); run deploy/security/make_security.sh DIR").
/// Does not check signatures or validity dates: Fast DDS does that at participant creation.
std::string validate_security_dir(const std::filesystem::path& security_dir, const std::string& role);

/// Sets the DDS-Security plugin properties of `qos` (PKI-DH, Access-Permissions, AES-GCM-GMAC) with
/// file:// URIs into `security_dir` (made absolute, so the process's working directory does not
/// matter) for participant `role`. Existing properties of the same name (e.g. from a secure XML
/// profile) are replaced, never duplicated. Call validate_security_dir first for a readable error:
/// with a missing or invalid file Fast DDS only reports "Problem creating RTPSParticipant".
/// Precondition: `role` is not empty.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                             const std::filesystem::path& security_dir, const std::string& role);

/// True if `qos` carries the DDS-Security authentication plugin property (e.g. from a secure profile).
bool has_security_properties(const eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace tandem::dds
