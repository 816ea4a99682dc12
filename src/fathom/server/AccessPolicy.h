#pragma once
// Who may talk to the explorer's server. A local server that a browser talks to can be reached by
// any page the browser shows, so (as Jupyter does) every request must carry a secret token that
// only the person who started the server saw, and its Host header must name the loopback address
// (a DNS-rebinding page's requests name the page's own host). The token may come as the query
// parameter `token`, the header X-Fathom-Token, or the cookie the page got on its first visit.
#include <string>
#include <string_view>

#include "fathom/core/Error.h"

namespace fathom {

// A request refused for who sent it or what it asked to touch (HTTP 403).
class AccessError : public Error {
 public:
  using Error::Error;
};

// A file or endpoint that does not exist (HTTP 404).
class NotFoundError : public Error {
 public:
  using Error::Error;
};

class AccessPolicy {
 public:
  // `token` empty: a fresh random 128-bit token.
  explicit AccessPolicy(int port, std::string token = {});

  const std::string& token() const { return token_; }
  int port() const { return port_; }
  void setPort(int port) { port_ = port; }
  // The cookie's name holds the port: cookies are shared between the ports of a host.
  std::string cookieName() const;
  // "fathom_token_P=T; HttpOnly; SameSite=Strict; Path=/"
  std::string cookie() const;

  // 127.0.0.1:P, localhost:P or [::1]:P (the port may be left out only for port 80).
  bool allowsHost(std::string_view host) const;
  // Whether one of the three carries the token (each may be empty).
  bool allowsToken(std::string_view query, std::string_view header, std::string_view cookieHeader) const;

 private:
  int port_;
  std::string token_;
};

// 32 hex digits from the operating system's random source.
std::string randomToken();

}  // namespace fathom
