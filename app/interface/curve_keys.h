// CurveZMQ key files for remote binds (docs/INTERFACE.md, Security). The server's key file holds
// its key pair as Z85 text in the czmq certificate style:
//   public-key = "<40 characters>"
//   secret-key = "<40 characters>"
// The allowlist holds one client public key (Z85, 40 characters) per line; a line starting with '#'
// is a comment (Z85 itself has '#'), and a line `public-key = "..."` (a client's czmq certificate
// pasted in) is read too.
#pragma once

#include <string>
#include <vector>

namespace tendril::app {

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;
};

// false with *error naming the file, the line and what is wrong.
bool LoadServerKey(const std::string& path, CurveKeyPair* out, std::string* error);
bool LoadClientKeys(const std::string& path, std::vector<std::string>* keys, std::string* error);
// A new key pair (zmq_curve_keypair); false when libzmq was built without CURVE.
bool MakeCurveKeyPair(CurveKeyPair* out);
// The key pair as a server key file's text.
std::string CurveKeyFileText(const CurveKeyPair& keys);

}  // namespace tendril::app
