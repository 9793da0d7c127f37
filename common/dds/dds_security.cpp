#include "dds/dds_security.hpp"

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <filesystem>
#include <fstream>
#include <memory>

namespace focusdepth {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  ERR_clear_error();
  throw DdsSecurityError("DDS Security file " + file + ": " + what);
}

Bio open(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) fail(file, "not found");
  if (!std::ifstream(file).good()) fail(file, "cannot be read");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot be read");
  return bio;
}

std::string time_text(const ASN1_TIME* t) {
  Bio mem(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(mem.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Cert read_certificate(const std::string& file) {
  Bio bio = open(file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "not a PEM certificate");
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) {
    fail(file, "certificate expired on " + time_text(X509_get0_notAfter(cert.get())));
  }
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) >= 0) {
    fail(file, "certificate not valid before " + time_text(X509_get0_notBefore(cert.get())));
  }
  return cert;
}

Store store_of(X509* ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  // Access-Permissions takes the CA's signature on documents whatever the key usage names.
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  return store;
}

void check_issued_by(X509* cert, const std::string& cert_file, X509* ca, const std::string& ca_file) {
  Store store = store_of(ca);
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    fail(cert_file, std::string("not issued by the identity CA ") + ca_file + " (" +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
}

void check_key(X509* cert, const std::string& cert_file, const std::string& key_file) {
  Bio bio = open(key_file);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(key_file, "not a PEM private key (or one with a passphrase)");
  if (X509_check_private_key(cert, key.get()) != 1) fail(key_file, "not the private key of " + cert_file);
}

void check_signed(const std::string& file, X509* ca, const std::string& ca_file) {
  Bio bio = open(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  if (!p7) fail(file, "not an S/MIME signed document");
  Store store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    fail(file, "signature does not verify against the permissions CA " + ca_file + " (tampered, or another CA)");
  }
}

}  // namespace

SecurityFiles SecurityFiles::of(const DdsSecurity& security, const std::string& participant_name) {
  const std::filesystem::path dir(security.dir);
  SecurityFiles f;
  f.identity = security.identity.empty() ? participant_name : security.identity;
  const std::filesystem::path id = dir / "identities" / f.identity;
  f.identity_ca = (dir / "identity_ca.pem").string();
  f.certificate = (id / "cert.pem").string();
  f.private_key = (id / "key.pem").string();
  f.permissions_ca = (dir / "permissions_ca.pem").string();
  f.governance = (dir / "governance.p7s").string();
  f.permissions = (id / "permissions.p7s").string();
  return f;
}

void check_security_files(const SecurityFiles& files) {
  if (!std::filesystem::is_directory(std::filesystem::path(files.certificate).parent_path())) {
    fail(std::filesystem::path(files.certificate).parent_path().string(),
         "no identity '" + files.identity + "' (make it with focusdepth-pki issue or services)");
  }
  const Cert identity_ca = read_certificate(files.identity_ca);
  const Cert cert = read_certificate(files.certificate);
  check_issued_by(cert.get(), files.certificate, identity_ca.get(), files.identity_ca);
  check_key(cert.get(), files.certificate, files.private_key);
  const Cert permissions_ca = read_certificate(files.permissions_ca);
  check_signed(files.governance, permissions_ca.get(), files.permissions_ca);
  check_signed(files.permissions, permissions_ca.get(), files.permissions_ca);
}

}  // namespace focusdepth
