#include "fathom/server/AccessPolicy.h"

#include <cstdio>
#include <random>

namespace fathom {
namespace {

// Compares without stopping at the first difference, so timing tells nothing about the token.
bool sameSecret(std::string_view given, std::string_view secret) {
  if (given.size() != secret.size()) return false;
  unsigned char difference = 0;
  for (size_t index = 0; index < secret.size(); ++index) difference |= (unsigned char)(given[index] ^ secret[index]);
  return difference == 0;
}

}  // namespace

std::string randomToken() {
  std::random_device device;  // /dev/urandom (or the CPU's generator) on Linux
  std::string token;
  for (int word = 0; word < 4; ++word) {
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08x", unsigned(device()));
    token += hex;
  }
  return token;
}

AccessPolicy::AccessPolicy(int port, std::string token)
    : port_(port), token_(token.empty() ? randomToken() : std::move(token)) {}

std::string AccessPolicy::cookieName() const { return "fathom_token_" + std::to_string(port_); }

std::string AccessPolicy::cookie() const { return cookieName() + "=" + token_ + "; HttpOnly; SameSite=Strict; Path=/"; }

bool AccessPolicy::allowsHost(std::string_view host) const {
  std::string port = std::to_string(port_);
  for (std::string_view name : {"127.0.0.1", "localhost", "[::1]"}) {
    if (host == std::string(name) + ":" + port) return true;
    if (port_ == 80 && host == name) return true;
  }
  return false;
}

bool AccessPolicy::allowsToken(std::string_view query, std::string_view header, std::string_view cookieHeader) const {
  if (!query.empty() && sameSecret(query, token_)) return true;
  if (!header.empty() && sameSecret(header, token_)) return true;
  // Cookie: a=1; fathom_token_P=T; b=2
  std::string name = cookieName() + "=";
  for (size_t start = 0; start < cookieHeader.size();) {
    size_t end = cookieHeader.find(';', start);
    if (end == std::string_view::npos) end = cookieHeader.size();
    std::string_view part = cookieHeader.substr(start, end - start);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    if (part.substr(0, name.size()) == name && sameSecret(part.substr(name.size()), token_)) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace fathom
