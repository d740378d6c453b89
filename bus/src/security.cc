#include "levyswarm/bus/security.h"

#include <cstdlib>
#include <filesystem>
#include <memory>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include "levyswarm/bus/participant.h"

namespace levyswarm::bus {

namespace fs = std::filesystem;

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  ERR_clear_error();
  throw BusError("security: " + file + ": " + what);
}

Cert read_cert(const std::string& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot be read");
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "is not a PEM certificate");
  return cert;
}

Store store_of(const std::string& ca_file) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), read_cert(ca_file).get()) != 1)
    fail(ca_file, "cannot be used as a CA");
  return store;
}

void verify_cert(const std::string& cert_file, const std::string& ca_file) {
  Cert cert = read_cert(cert_file);
  Store store = store_of(ca_file);
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1)
    fail(cert_file, "cannot be checked");
  if (X509_verify_cert(ctx.get()) != 1)
    fail(cert_file, std::string("is not signed by ") + fs::path(ca_file).filename().string() + " (" +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
}

// The check Fast DDS makes of governance and permissions documents: S/MIME signed by the CA.
void verify_smime(const std::string& file, const std::string& ca_file) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  if (!in) fail(file, "cannot be read");
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(file, "is not an S/MIME signed document");
  Store store = store_of(ca_file);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    fail(file, "its signature does not verify against " + fs::path(ca_file).filename().string() +
                   " (tampered with, or signed by another CA)");
}

void check_key(const std::string& key_file, const std::string& cert_file) {
  Bio bio(BIO_new_file(key_file.c_str(), "r"));
  if (!bio) fail(key_file, "cannot be read");
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(key_file, "is not an unencrypted PEM private key");
  if (X509_check_private_key(read_cert(cert_file).get(), key.get()) != 1)
    fail(key_file, "does not match " + fs::path(cert_file).filename().string());
}

}  // namespace

std::string resolve_security_dir(const std::string& security_dir) {
  if (!security_dir.empty()) return security_dir;
  if (const char* env = std::getenv("LEVYSWARM_SECURITY"); env && *env) return env;
  return {};
}

EnclaveFiles check_enclave(const std::string& dir, const std::string& name) {
  std::error_code ec;
  const fs::path root = fs::absolute(dir, ec);
  if (!fs::is_directory(root))
    throw BusError("security: keystore '" + dir + "' is not a folder (make one with levyswarm keys init)");
  const fs::path enclave = root / "enclaves" / name;
  if (!fs::is_directory(enclave))
    throw BusError("security: no enclave '" + name + "' in " + dir + " (add it with: levyswarm keys add " +
                   dir + " " + name + ")");
  EnclaveFiles f;
  f.identity_ca = (enclave / "identity_ca.cert.pem").string();
  f.certificate = (enclave / "cert.pem").string();
  f.private_key = (enclave / "key.pem").string();
  f.permissions_ca = (enclave / "permissions_ca.cert.pem").string();
  f.governance = (enclave / "governance.p7s").string();
  f.permissions = (enclave / "permissions.p7s").string();
  for (const std::string* p : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca,
                               &f.governance, &f.permissions})
    if (!fs::is_regular_file(*p)) fail(*p, "is missing");
  verify_cert(f.certificate, f.identity_ca);
  check_key(f.private_key, f.certificate);
  verify_smime(f.governance, f.permissions_ca);
  verify_smime(f.permissions, f.permissions_ca);
  return f;
}

}  // namespace levyswarm::bus
