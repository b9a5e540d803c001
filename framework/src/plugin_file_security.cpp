#include "estgraph/framework/plugin_file_security.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace estgraph::framework {

namespace {
bool group_or_other_writable(std::uint32_t mode) { return (mode & (S_IWGRP | S_IWOTH)) != 0; }
bool foreign_owner(std::uint32_t owner, std::uint32_t user) { return owner != 0 && owner != user; }

std::string quoted(const std::filesystem::path& path) {
  // Single quotes for a shell; a quote inside the path is closed, escaped and reopened.
  std::string out = "'";
  for (char c : path.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

bool insecure_plugins_allowed() {
  const char* value = std::getenv(kAllowInsecurePluginsVariable);
  return value != nullptr && std::strcmp(value, "1") == 0;
}

std::string plugin_permission_problem(std::uint32_t mode, std::uint32_t owner, std::uint32_t user) {
  std::string out;
  if (group_or_other_writable(mode)) {
    const bool group = (mode & S_IWGRP) != 0, others = (mode & S_IWOTH) != 0;
    char octal[16];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode & 07777));
    out = std::string("is writable by ") + (group && others ? "group and others" : group ? "its group" : "others") +
          " (mode " + octal + ")";
  }
  if (foreign_owner(owner, user)) {
    if (!out.empty()) out += " and ";
    out += "is owned by uid " + std::to_string(owner) + " (not you, uid " + std::to_string(user) + ", nor root)";
  }
  return out;
}

std::string plugin_permission_fix(std::uint32_t mode, std::uint32_t owner, std::uint32_t user,
                                  const std::filesystem::path& path) {
  std::string out;
  if (group_or_other_writable(mode)) out = "chmod go-w " + quoted(path);
  if (foreign_owner(owner, user))
    out += (out.empty() ? "" : "; ") + std::string("chown ") + std::to_string(user) + " " + quoted(path) +
           " (or use a copy you own)";
  return out;
}

std::string plugin_path_problem(const std::filesystem::path& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  const std::uint32_t user = static_cast<std::uint32_t>(::geteuid());
  const std::string problem = plugin_permission_problem(st.st_mode, st.st_uid, user);
  if (problem.empty()) return "";
  return what + " " + path.string() + " " + problem +
         " — anyone with write access to it can make estgraph run their code; fix: " +
         plugin_permission_fix(st.st_mode, st.st_uid, user, path) + " (or set " + kAllowInsecurePluginsVariable +
         "=1 to load it anyway)";
}

}  // namespace estgraph::framework
