#include "app/interface/curve_keys.h"

#include <zmq.h>

#include <fstream>
#include <sstream>

namespace tendril::app {
namespace {

bool IsZ85Key(const std::string& k) {
  if (k.size() != 40) return false;
  uint8_t bin[32];
  return zmq_z85_decode(bin, k.c_str()) != nullptr;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// `name = "value"` lines; true when the line is one, with *value unquoted.
bool KeyLine(const std::string& line, const std::string& name, std::string* value) {
  const std::string t = Trim(line);
  if (t.rfind(name, 0) != 0) return false;
  const size_t eq = t.find('=', name.size());
  if (eq == std::string::npos || !Trim(t.substr(name.size(), eq - name.size())).empty())
    return false;
  std::string v = Trim(t.substr(eq + 1));
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
  *value = v;
  return true;
}

bool ReadLines(const std::string& path, std::vector<std::string>* lines, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot read the key file";
    return false;
  }
  for (std::string line; std::getline(in, line);) lines->push_back(line);
  return true;
}

}  // namespace

bool LoadServerKey(const std::string& path, CurveKeyPair* out, std::string* error) {
  std::vector<std::string> lines;
  if (!ReadLines(path, &lines, error)) return false;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string v;
    std::string* dst = nullptr;
    if (KeyLine(lines[i], "public-key", &v)) dst = &out->public_key;
    if (KeyLine(lines[i], "secret-key", &v)) dst = &out->secret_key;
    if (dst == nullptr) continue;
    if (!IsZ85Key(v)) {
      *error = path + ":" + std::to_string(i + 1) + ": not a Z85 key of 40 characters";
      return false;
    }
    *dst = v;
  }
  if (out->secret_key.empty()) {
    *error = path + ": no 'secret-key = \"...\"' line (the server's CurveZMQ secret key)";
    return false;
  }
  return true;
}

bool LoadClientKeys(const std::string& path, std::vector<std::string>* keys, std::string* error) {
  std::vector<std::string> lines;
  if (!ReadLines(path, &lines, error)) return false;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string t = Trim(lines[i]);
    if (t.empty() || t[0] == '#') continue;  // Z85 has '#' too: only whole-line comments
    std::string v;
    if (KeyLine(t, "secret-key", &v)) {
      *error = path + ":" + std::to_string(i + 1) + ": a secret key in the client allowlist";
      return false;
    }
    if (KeyLine(t, "public-key", &v)) t = v;
    if (!IsZ85Key(t)) {
      *error = path + ":" + std::to_string(i + 1) + ": not a Z85 public key of 40 characters";
      return false;
    }
    keys->push_back(t);
  }
  if (keys->empty()) {
    *error = path + ": no client public key (the allowlist is empty)";
    return false;
  }
  return true;
}

bool MakeCurveKeyPair(CurveKeyPair* out) {
  char pub[41] = {}, sec[41] = {};
  if (zmq_curve_keypair(pub, sec) != 0) return false;
  out->public_key = pub;
  out->secret_key = sec;
  return true;
}

std::string CurveKeyFileText(const CurveKeyPair& keys) {
  return "# Tendril interface server key pair (CurveZMQ, Z85). Keep the secret key private.\n"
         "public-key = \"" +
         keys.public_key + "\"\nsecret-key = \"" + keys.secret_key + "\"\n";
}

}  // namespace tendril::app
