#include "tandem/dds/security.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace tandem::dds {

namespace {

namespace fs = std::filesystem;

struct SecurityFile {
  fs::path path;
  std::string what;
};

std::vector<SecurityFile> files_of(const fs::path& dir, const std::string& role) {
  return {
      {dir / "identity_ca.pem", "identity CA certificate"},
      {dir / "permissions_ca.pem", "permissions CA certificate"},
      {dir / "governance.p7s", "signed governance document"},
      {dir / role / "cert.pem", "identity certificate of " + role},
      {dir / role / "key.pem", "private key of " + role},
      {dir / role / "permissions.p7s", "signed permissions document of " + role},
  };
}

// Absolute, so that a participant started from another working directory finds the same files.
fs::path absolute_dir(const fs::path& dir) {
  std::error_code ec;
  fs::path abs = fs::absolute(dir, ec);
  return ec ? dir : abs.lexically_normal();
}

std::string uri(const fs::path& p) { return "file://" + p.string(); }

void set_property(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name,
                  const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  props.emplace_back(name, value);
}

}  // namespace

std::vector<fs::path> security_files(const fs::path& security_dir, const std::string& role) {
  std::vector<fs::path> out;
  for (const auto& f : files_of(security_dir, role)) out.push_back(f.path);
  return out;
}

std::string validate_security_dir(const fs::path& security_dir, const std::string& role) {
  const std::string hint = "; run deploy/security/make_security.sh " + security_dir.string() +
                           " (and copy the shared files and the " + role + "/ folder to this host)";
  if (role.empty()) return "security: empty participant role";
  if (role.find('/') != std::string::npos || role == "." || role == "..") {
    return "security: invalid participant role '" + role + "'";
  }
  std::error_code ec;
  if (!fs::is_directory(security_dir, ec)) {
    return "security: directory " + security_dir.string() + " does not exist" + hint;
  }
  for (const auto& f : files_of(security_dir, role)) {
    const std::string label = f.path.string() + " (" + f.what + ")";
    if (!fs::exists(f.path, ec)) return "security: missing " + label + hint;
    if (!fs::is_regular_file(f.path, ec)) return "security: not a regular file: " + label;
    if (fs::file_size(f.path, ec) == 0 || ec) return "security: empty file: " + label;
    std::ifstream in(f.path, std::ios::binary);
    if (!in.good()) return "security: cannot read " + label + " (permissions?)";
  }
  return {};
}

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const fs::path& security_dir,
                             const std::string& role) {
  if (role.empty()) throw std::invalid_argument("add_security_properties: empty role");
  const fs::path dir = absolute_dir(security_dir);
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string ac = "dds.sec.access.builtin.Access-Permissions.";
  const std::pair<std::string, std::string> props[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {pki + "identity_ca", uri(dir / "identity_ca.pem")},
      {pki + "identity_certificate", uri(dir / role / "cert.pem")},
      {pki + "private_key", uri(dir / role / "key.pem")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {ac + "permissions_ca", uri(dir / "permissions_ca.pem")},
      {ac + "governance", uri(dir / "governance.p7s")},
      {ac + "permissions", uri(dir / role / "permissions.p7s")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : props) set_property(qos, name, value);
}

bool has_security_properties(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& p : qos.properties().properties()) {
    if (p.name() == "dds.sec.auth.plugin") return true;
  }
  return false;
}

}  // namespace tandem::dds
