#pragma once
// A throwaway CA with a server certificate (SAN 127.0.0.1 and localhost) and a client
// certificate, made with the openssl command line at test time in a fresh temporary directory
// (no key is ever committed). EC P-256 keys: quick to make.

#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace geodesic::server::testing {

struct TestCerts {
  std::string dir;
  bool ok = false;
  std::string Path(const std::string& name) const { return dir + "/" + name; }
  std::string Read(const std::string& name) const {
    std::ifstream in(Path(name));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  TestCerts() {
    char templ[] = "/tmp/geodesic-certs-XXXXXX";
    if (mkdtemp(templ) == nullptr) return;
    dir = templ;
    const std::string d = "'" + dir + "'";
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    const std::string script =
        "set -e; cd " + d + "; exec 2>openssl.log\n" + "openssl req -x509 " + key +
        " -keyout ca.key -out ca.crt -days 2 -subj /CN=geodesic-test-ca >/dev/null\n"
        "openssl req " +
        key +
        " -keyout server.key -out server.csr -subj /CN=localhost >/dev/null\n"
        "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\nextendedKeyUsage=serverAuth\\n' "
        "> server.ext\n"
        "openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 2 "
        "-out server.crt -extfile server.ext >/dev/null\n"
        "openssl req " +
        key +
        " -keyout client.key -out client.csr -subj /CN=geodesic-test-client >/dev/null\n"
        "printf 'extendedKeyUsage=clientAuth\\n' > client.ext\n"
        "openssl x509 -req -in client.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 2 "
        "-out client.crt -extfile client.ext >/dev/null\n"
        // A second CA, for certificates nobody here trusts.
        "openssl req -x509 " +
        key + " -keyout other-ca.key -out other-ca.crt -days 2 -subj /CN=other-ca >/dev/null\n";
    ok = std::system(("bash -c \"$(cat <<'EOS'\n" + script + "EOS\n)\"").c_str()) == 0;
  }
  ~TestCerts() {
    if (!dir.empty()) std::system(("rm -rf '" + dir + "'").c_str());
  }
  TestCerts(const TestCerts&) = delete;
  TestCerts& operator=(const TestCerts&) = delete;
};

}  // namespace geodesic::server::testing
