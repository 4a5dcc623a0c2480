// Which backend a --db string names, and how it is shown in messages (never with its password).
// Pure string work, so the build without PostgreSQL recognises (and refuses clearly) a server.
#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "trocar/metrics/store.h"

namespace trocar::metrics {

namespace {

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

bool is_uri(const std::string& t) {
  return starts_with(t, "postgresql://") || starts_with(t, "postgres://");
}

// the connection keywords of libpq 15 (its documentation, "Parameter Key Words")
const char* const kKeywords[] = {"host",
                                 "hostaddr",
                                 "port",
                                 "dbname",
                                 "user",
                                 "password",
                                 "passfile",
                                 "channel_binding",
                                 "connect_timeout",
                                 "client_encoding",
                                 "options",
                                 "application_name",
                                 "fallback_application_name",
                                 "keepalives",
                                 "keepalives_idle",
                                 "keepalives_interval",
                                 "keepalives_count",
                                 "tcp_user_timeout",
                                 "replication",
                                 "gssencmode",
                                 "sslmode",
                                 "requiressl",
                                 "sslcompression",
                                 "sslcert",
                                 "sslkey",
                                 "sslpassword",
                                 "sslrootcert",
                                 "sslcrl",
                                 "sslcrldir",
                                 "sslsni",
                                 "requirepeer",
                                 "ssl_min_protocol_version",
                                 "ssl_max_protocol_version",
                                 "krbsrvname",
                                 "gsslib",
                                 "service",
                                 "target_session_attrs"};

// [begin, end) of every value of `key` in a key=value string (values may be 'quoted')
std::vector<std::pair<std::size_t, std::size_t>> kv_values(const std::string& t,
                                                           const std::string& key) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    const std::size_t k0 = i;
    while (i < t.size() && t[i] != '=' && !std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    const std::string k = t.substr(k0, i - k0);
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (i >= t.size() || t[i] != '=') {
      if (i == k0) ++i;  // never stall on a stray character
      continue;
    }
    ++i;
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    std::size_t v0 = i;
    if (i < t.size() && t[i] == '\'') {
      v0 = ++i;
      while (i < t.size() && t[i] != '\'') i += (t[i] == '\\' && i + 1 < t.size()) ? 2 : 1;
      // a closing quote not followed by a space is malformed (libpq refuses it): where the value
      // really ends is anyone's guess, so everything after its start counts as secret
      const bool clean = i + 1 >= t.size() || std::isspace(static_cast<unsigned char>(t[i + 1]));
      if (k == key) out.emplace_back(v0, clean ? std::min(i, t.size()) : t.size());
      if (i < t.size()) ++i;
    } else {
      while (i < t.size() && !std::isspace(static_cast<unsigned char>(t[i])))
        i += (t[i] == '\\' && i + 1 < t.size()) ? 2 : 1;
      if (k == key) out.emplace_back(v0, std::min(i, t.size()));
    }
  }
  return out;
}

// the URI's authority user:password@ part: [begin, end) of the password, if any
std::optional<std::pair<std::size_t, std::size_t>> uri_password(const std::string& t) {
  const std::size_t a = t.find("://") + 3;
  const std::size_t end = t.find_first_of("/?", a);
  const std::size_t auth_end = end == std::string::npos ? t.size() : end;
  const std::size_t at = t.rfind('@', auth_end == 0 ? 0 : auth_end - 1);
  if (at == std::string::npos || at < a) return std::nullopt;
  const std::size_t colon = t.find(':', a);
  if (colon == std::string::npos || colon > at) return std::nullopt;
  return std::make_pair(colon + 1, at);
}

// every password=... in a URI's query string
std::vector<std::pair<std::size_t, std::size_t>> uri_query_passwords(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t q = t.find('?');
  while (q != std::string::npos && q < t.size()) {
    const std::size_t p = q + 1;
    const std::size_t amp = t.find('&', p);
    const std::size_t e = amp == std::string::npos ? t.size() : amp;
    for (const char* key : {"password=", "sslpassword="})
      if (t.compare(p, std::char_traits<char>::length(key), key) == 0)
        out.emplace_back(p + std::char_traits<char>::length(key), e);
    q = amp;
  }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> secret_ranges(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> r;
  if (is_uri(t)) {
    if (auto p = uri_password(t)) r.push_back(*p);
    auto q = uri_query_passwords(t);
    r.insert(r.end(), q.begin(), q.end());
  } else {
    for (const char* key : {"password", "sslpassword"}) {
      auto v = kv_values(t, key);
      r.insert(r.end(), v.begin(), v.end());
    }
  }
  return r;
}

}  // namespace

bool is_server_target(const std::string& t) {
  if (is_uri(t)) return true;
  std::size_t i = 0;
  while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  std::size_t k = i;
  while (k < t.size() && (std::islower(static_cast<unsigned char>(t[k])) || t[k] == '_')) ++k;
  const std::string word = t.substr(i, k - i);
  while (k < t.size() && std::isspace(static_cast<unsigned char>(t[k]))) ++k;
  if (k >= t.size() || t[k] != '=') return false;
  return std::find(std::begin(kKeywords), std::end(kKeywords), word) != std::end(kKeywords);
}

std::string redact_target(const std::string& t) {
  if (!is_server_target(t)) return t;
  auto ranges = secret_ranges(t);
  std::sort(ranges.begin(), ranges.end());
  std::string out;
  std::size_t at = 0;
  for (const auto& [b, e] : ranges) {
    if (b < at) continue;
    out.append(t, at, b - at);
    out += "***";
    at = e;
  }
  out.append(t, at, std::string::npos);
  return out;
}

std::string redact_message(const std::string& text, const std::string& target) {
  if (!is_server_target(target)) return text;
  std::string out = text;
  for (const auto& [b, e] : secret_ranges(target)) {
    const std::string secret = target.substr(b, e - b);
    if (secret.empty()) continue;
    for (std::size_t p = out.find(secret); p != std::string::npos; p = out.find(secret, p + 3))
      out.replace(p, secret.size(), "***");
  }
  return out;
}

}  // namespace trocar::metrics
