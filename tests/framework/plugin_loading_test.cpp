// Discovery, loading, handshake refusal, kind check and lifetime of plugin libraries, on the
// test plugins built by tests/framework/CMakeLists.txt.
#include <gtest/gtest.h>

#include <grp.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "estgraph/error.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/framework/graph.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/plugin_file_security.hpp"
#include "estgraph/framework/plugin_library.hpp"
#include "estgraph/framework/plugin_registry.hpp"
#include "estgraph/sink.hpp"
#include "estgraph/source.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

const fs::path kPlugins = ESTGRAPH_TEST_PLUGIN_DIR;

std::string load_error(const fs::path& file) {
  try {
    fw::PluginLibrary::load(file);
  } catch (const estgraph::PluginError& e) {
    return e.what();
  }
  return "(loaded without error)";
}

TEST(PluginRegistry, DiscoversTheGoodPluginsAndSkipsOtherLibraries) {
  fw::PluginRegistry registry({kPlugins / "good"});
  const std::vector<std::string> expected = {"filter.phased_work", "filter.throwing", "filter.toy_kalman", "filter.wrong_kind",
                                             "learner.toy_drift", "model.toy_random_walk", "sink.toy_csv",
                                             "source.toy_random"};
  EXPECT_EQ(registry.names(), expected);
  EXPECT_TRUE(registry.refusals().empty());  // libnot_a_plugin.so is skipped, not refused
  EXPECT_FALSE(fw::PluginLibrary::is_plugin_file(kPlugins / "good" / "libnot_a_plugin.so"));
  EXPECT_TRUE(fw::PluginLibrary::is_plugin_file(kPlugins / "good" / "filter_toy_kalman.so"));
  EXPECT_FALSE(fw::PluginLibrary::is_plugin_file(kPlugins / "good" / "does_not_exist.so"));
  const auto library = registry.require("filter.toy_kalman");
  EXPECT_EQ(library->label(), "filter.toy_kalman 0.3.1");
  EXPECT_EQ(library->manifest().kind, estgraph::PluginKind::Filter);
  EXPECT_EQ(library->path(), fs::canonical(kPlugins / "good" / "filter_toy_kalman.so"));
}

TEST(PluginRegistry, NonPluginFilesAreNotPlugins) {
  const fs::path text = fs::path(ESTGRAPH_TEST_WORK_DIR) / "plain.so";
  fs::create_directories(text.parent_path());
  std::ofstream(text) << "not an ELF file";
  EXPECT_FALSE(fw::PluginLibrary::is_plugin_file(text));
  // A plugin cut short (a copy interrupted): its section headers or symbols are missing.
  std::ifstream in(kPlugins / "good" / "filter_toy_kalman.so", std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::size_t kept : {std::size_t{16}, std::size_t{64}, std::size_t{4096}, whole.size() - 100}) {
    const fs::path cut = fs::path(ESTGRAPH_TEST_WORK_DIR) / "cut.so";
    std::ofstream(cut, std::ios::binary) << whole.substr(0, kept);
    EXPECT_FALSE(fw::PluginLibrary::is_plugin_file(cut)) << kept << " bytes";
  }
}

TEST(PluginRegistry, FirstFolderWinsAndTheOtherIsRecordedAsShadowed) {
  fw::PluginRegistry registry({kPlugins / "good", kPlugins / "good"});  // same folder twice: no duplicates
  EXPECT_TRUE(registry.shadowed().empty());
  fw::PluginRegistry two;
  two.scan(kPlugins / "good");
  const fs::path copy = fs::path(ESTGRAPH_TEST_WORK_DIR) / "shadow";
  fs::create_directories(copy);
  fs::copy_file(kPlugins / "good" / "sink_toy_csv.so", copy / "sink_toy_csv.so", fs::copy_options::overwrite_existing);
  two.scan(copy);
  ASSERT_EQ(two.shadowed().size(), 1u);
  EXPECT_NE(two.shadowed()[0].find("sink.toy_csv in " + (copy / "sink_toy_csv.so").string() + " is shadowed by"),
            std::string::npos);
  EXPECT_EQ(two.require("sink.toy_csv")->path().parent_path(), fs::canonical(kPlugins / "good"));
}

TEST(PluginRegistry, UnknownNamesListCloseNames) {
  fw::PluginRegistry registry({kPlugins / "good"});
  const std::string m = registry.unknown_plugin_message("filter.toy_kalmen");
  EXPECT_NE(m.find("unknown plugin 'filter.toy_kalmen'; close names: filter.toy_kalman"), std::string::npos) << m;
  EXPECT_NE(m.find("searched: " + (kPlugins / "good").string()), std::string::npos) << m;
  const std::string kind = registry.unknown_plugin_message("learner.zzzzzzzzzzzzzz");
  EXPECT_NE(kind.find("plugins of kind 'learner': learner.toy_drift"), std::string::npos) << kind;
  EXPECT_THROW(registry.require("nothing.at_all"), estgraph::PluginError);
}

TEST(Handshake, MismatchNamesBothValues) {
  estgraph_plugin_handshake host = fw::host_handshake();
  EXPECT_EQ(fw::handshake_mismatch(host, host), "");
  estgraph_plugin_handshake plugin = host;
  plugin.abi_version = 2;
  host.abi_version = 1;
  EXPECT_EQ(fw::handshake_mismatch(plugin, host), "SDK ABI version 2, host 1");
  plugin = host;
  plugin.eigen_minor = host.eigen_minor + 1;
  plugin.eigen_max_align_bytes = 32;
  host.eigen_max_align_bytes = 16;
  EXPECT_EQ(fw::handshake_mismatch(plugin, host),
            "Eigen version " + std::to_string(host.eigen_world) + "." + std::to_string(host.eigen_major) + "." +
                std::to_string(host.eigen_minor + 1) + ", host " + std::to_string(host.eigen_world) + "." +
                std::to_string(host.eigen_major) + "." + std::to_string(host.eigen_minor) +
                "; EIGEN_MAX_ALIGN_BYTES 32, host 16");
  plugin = host;
  plugin.simd_flags = ESTGRAPH_SIMD_SSE2 | ESTGRAPH_SIMD_AVX | ESTGRAPH_SIMD_AVX2;
  host.simd_flags = ESTGRAPH_SIMD_SSE2;
  EXPECT_EQ(fw::handshake_mismatch(plugin, host), "Eigen SIMD flags SSE2+AVX+AVX2, host SSE2");
  plugin = host;
  plugin.api_minor = host.api_minor + 1;  // built against a newer API than the host has
  EXPECT_NE(fw::handshake_mismatch(plugin, host).find("SDK API version"), std::string::npos);
  plugin = host;
  plugin.api_minor = host.api_minor;
  plugin.magic = 0;
  EXPECT_NE(fw::handshake_mismatch(plugin, host).find("not an estgraph plugin record"), std::string::npos);
}

TEST(Handshake, WrongAbiPluginIsRefusedWithBothVersions) {
  const fs::path file = fs::canonical(kPlugins / "bad-abi" / "filter_bad_abi.so");
  EXPECT_EQ(load_error(file), "plugin " + file.string() + " (filter.bad_abi): SDK ABI version 999, host " +
                                  std::to_string(ESTGRAPH_SDK_ABI_VERSION) +
                                  " — rebuild the plugin against this SDK with the host's compiler settings");
  fw::PluginRegistry registry({kPlugins / "bad-abi"});
  EXPECT_TRUE(registry.names().empty());
  ASSERT_EQ(registry.refusals().size(), 1u);
  EXPECT_EQ(registry.refusals()[0].guessed_name, "filter.bad_abi");
  // Asking for it by name explains the refusal instead of "unknown plugin".
  EXPECT_NE(registry.unknown_plugin_message("filter.bad_abi").find("was found but refused: plugin "), std::string::npos);
}

TEST(Handshake, DifferentEigenAlignmentIsRefused) {
  const fs::path file = fs::canonical(kPlugins / "bad-align" / "filter_bad_align.so");
  const std::string host = std::to_string(fw::host_handshake().eigen_max_align_bytes);
  EXPECT_EQ(load_error(file), "plugin " + file.string() + " (filter.bad_align): EIGEN_MAX_ALIGN_BYTES 64, host " + host +
                                  " — rebuild the plugin against this SDK with the host's compiler settings");
}

TEST(Handshake, DifferentVectorisationIsRefused) {
  const fs::path file = fs::canonical(kPlugins / "bad-simd" / "filter_bad_simd.so");
  const std::string message = load_error(file);
  const std::string host = fw::simd_flags_name(fw::host_handshake().simd_flags);
  ASSERT_NE(host, "none") << "the host is built without SIMD: this test needs another probe";
  EXPECT_NE(message.find("plugin " + file.string() + " (filter.bad_simd): "), std::string::npos) << message;
  EXPECT_NE(message.find("Eigen SIMD flags none, host " + host), std::string::npos) << message;
}

TEST(PluginLibrary, KindMismatchIsRefusedAtCreation) {
  fw::PluginRegistry registry({kPlugins / "good"});
  const auto library = registry.require("filter.wrong_kind");
  try {
    library->create(estgraph::Parameters("kf", {}));
    FAIL() << "no exception";
  } catch (const estgraph::PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("(filter.wrong_kind): manifest declares kind 'filter', but the object it "
                                         "created is a 'sink'"),
              std::string::npos)
        << e.what();
  }
}

TEST(PluginLibrary, ObjectsAndTheirProductsOutliveRegistryAndPluginObject) {
  std::shared_ptr<estgraph::Source> source;
  std::weak_ptr<const fw::PluginLibrary> weak;
  {
    fw::PluginRegistry registry({kPlugins / "good"});
    const auto library = registry.require("source.toy_random");
    weak = library;
    std::map<std::string, estgraph::Value> values;
    for (const auto& spec : library->manifest().parameters.specs()) values[spec.name] = *spec.default_value;
    source = library->create_as<estgraph::Source>(estgraph::Parameters("data", values));
  }
  // Registry and every other reference are gone: the object still runs the plugin's code.
  ASSERT_FALSE(weak.expired());
  estgraph::RunContext context;
  context.seed = 5;
  estgraph::NullReporter reporter;
  context.reporter = &reporter;
  estgraph::DataSetPtr data = source->generate(context);
  source.reset();
  // The data set's control block was made by the plugin (make_shared): releasing it after
  // the last plugin object calls plugin code, so the library must still be mapped.
  ASSERT_FALSE(weak.expired());
  EXPECT_EQ(data->epoch_count(), 50);
  data.reset();
  // Loading the same file again gives the same library (once per process).
  fw::PluginRegistry again({kPlugins / "good"});
  EXPECT_EQ(again.require("source.toy_random"), weak.lock());
}

TEST(PluginLibrary, WrongInterfaceIsAPluginError) {
  fw::PluginRegistry registry({kPlugins / "good"});
  std::map<std::string, estgraph::Value> values;
  const auto library = registry.require("sink.toy_csv");
  for (const auto& spec : library->manifest().parameters.specs()) values[spec.name] = *spec.default_value;
  EXPECT_THROW(library->create_as<estgraph::Filter>(estgraph::Parameters("csv", values)), estgraph::PluginError);
  EXPECT_NE(library->create_as<estgraph::Sink>(estgraph::Parameters("csv", values)), nullptr);
}

// ---- plugin loading as an attack surface -------------------------------------------------

/// Gives `path` a group that has other members than its owner (a group-writable file in the
/// owner's private group is accepted); false when the user can choose no such group.
bool give_shared_group(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (!fw::is_private_group(st.st_gid, st.st_uid)) return true;
  std::vector<gid_t> groups(static_cast<std::size_t>(std::max(::getgroups(0, nullptr), 0)));
  if (!groups.empty()) groups.resize(static_cast<std::size_t>(::getgroups(static_cast<int>(groups.size()), groups.data())));
  if (::geteuid() == 0) groups.insert(groups.end(), {65534, 100, 1});  // nogroup, users, daemon
  for (gid_t g : groups)
    if (!fw::is_private_group(g, st.st_uid) && ::chown(path.c_str(), static_cast<uid_t>(-1), g) == 0) return true;
  return false;
}

/// "group and others" for a 0666/0777 path, "others" when its group is the owner's private
/// group (then group write is accepted, see plugin_file_security.hpp).
std::string others_of(const fs::path& path) {
  struct stat st {};
  ::stat(path.c_str(), &st);
  return fw::is_private_group(st.st_gid, st.st_uid) ? "others" : "group and others";
}

/// A fresh folder under the test work folder with `mode`, holding a copy of each `plugins`
/// file of the good folder (mode `file_mode`). Each test uses its own folder names: libraries
/// are loaded once per process and path.
fs::path plugin_folder(const std::string& name, fs::perms mode, const std::vector<std::string>& plugins,
                       fs::perms file_mode = fs::perms(0644)) {
  const fs::path folder = fs::path(ESTGRAPH_TEST_WORK_DIR) / "security" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const std::string& file : plugins) {
    fs::copy_file(kPlugins / "good" / file, folder / file);
    fs::permissions(folder / file, file_mode);
    give_shared_group(folder / file);  // where possible: the messages then name the group too
  }
  fs::permissions(folder, mode);  // whatever the umask
  give_shared_group(folder);
  return fs::canonical(folder);
}

/// Sets ESTGRAPH_ALLOW_INSECURE_PLUGINS for the scope.
struct AllowInsecurePlugins {
  AllowInsecurePlugins() { ::setenv(fw::kAllowInsecurePluginsVariable, "1", 1); }
  ~AllowInsecurePlugins() { ::unsetenv(fw::kAllowInsecurePluginsVariable); }
};

TEST(PluginFileSecurity, TheRuleOnStatFields) {
  // Tests run as root in CI, where every file is root's: the ownership rule is tested here.
  EXPECT_EQ(fw::plugin_permission_problem(S_IFDIR | 0755, 1000, 1000), "");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0644, 0, 1000), "");  // root's files are trusted
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0555, 1000, 1000), "");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFDIR | 0775, 1000, 1000), "is writable by its group (mode 0775)");
  // ... unless the group is the owner's private group (user private groups, umask 002).
  EXPECT_EQ(fw::plugin_permission_problem(S_IFDIR | 0775, 1000, 1000, /*private_group=*/true), "");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFDIR | 0777, 1000, 1000, true), "is writable by others (mode 0777)");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0646, 1000, 1000), "is writable by others (mode 0646)");
  // The sticky bit does not help: /tmp lets anyone add a library next to yours.
  EXPECT_EQ(fw::plugin_permission_problem(S_IFDIR | 01777, 0, 1000), "is writable by group and others (mode 1777)");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0644, 1001, 1000),
            "is owned by uid 1001 (not you, uid 1000, nor root)");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0644, 1000, 0), "is owned by uid 1000 (not you, uid 0, nor root)");
  EXPECT_EQ(fw::plugin_permission_problem(S_IFREG | 0666, 1001, 1000),
            "is writable by group and others (mode 0666) and is owned by uid 1001 (not you, uid 1000, nor root)");
  EXPECT_EQ(fw::plugin_permission_fix(S_IFDIR | 01777, 0, 1000, "/tmp/my plugins"), "chmod go-w '/tmp/my plugins'");
  EXPECT_EQ(fw::plugin_permission_fix(S_IFREG | 0664, 1001, 1000, "/x/it's.so"),
            "chmod go-w '/x/it'\\''s.so'; chown 1000 '/x/it'\\''s.so' (or use a copy you own)");
  // The path's own rule is the process's: a missing path is not this check's business.
  EXPECT_EQ(fw::plugin_path_problem("/does/not/exist", "plugin folder"), "");
}

TEST(PluginFileSecurity, PrivateGroupsFromTheDatabases) {
  // root's group 0 has root as its only member on Debian; nogroup is nobody's, not root's.
  const struct group* nogroup = ::getgrnam("nogroup");
  if (nogroup != nullptr) EXPECT_FALSE(fw::is_private_group(nogroup->gr_gid, 0));
  EXPECT_FALSE(fw::is_private_group(4000000000u, 0));  // no such group
}

TEST(PluginFileSecurity, AWorldWritableFolderIsRefusedWholeWithTheFix) {
  for (const auto& [name, mode, octal] : {std::tuple{"loose", fs::perms(0777), "0777"},
                                         std::tuple{"sticky", fs::perms(01777), "1777"}}) {
    const fs::path folder = plugin_folder(name, mode, {"sink_toy_csv.so"});
    fw::PluginRegistry registry({folder});
    EXPECT_TRUE(registry.names().empty()) << name;
    ASSERT_EQ(registry.refusals().size(), 1u) << name;
    const fw::PluginRefusal& refusal = registry.refusals()[0];
    EXPECT_EQ(refusal.path, folder);
    EXPECT_EQ(refusal.reason, "plugin folder " + folder.string() + " is writable by " + others_of(folder) + " (mode " + octal +
                                  ") — anyone with write access to it can make estgraph run their code; fix: chmod "
                                  "go-w '" + folder.string() + "' (or set ESTGRAPH_ALLOW_INSECURE_PLUGINS=1 to load "
                                  "it anyway)");
    EXPECT_EQ(refusal.folder_contents, std::vector<std::string>{"sink.toy_csv"});
    // Asked for by name, the plugin is "found but refused", with the reason.
    EXPECT_EQ(registry.unknown_plugin_message("sink.toy_csv"), "plugin 'sink.toy_csv' was found but refused: " + refusal.reason);
  }
}

TEST(PluginFileSecurity, AGroupWritableLibraryIsRefusedBeforeItIsLoaded) {
  const fs::path folder = plugin_folder("loose_file", fs::perms(0755), {"sink_toy_csv.so"}, fs::perms(0664));
  const fs::path file = folder / "sink_toy_csv.so";
  if (!give_shared_group(file)) GTEST_SKIP() << "every group this user may choose is its private group";
  EXPECT_EQ(load_error(file), "plugin " + file.string() + " (sink.toy_csv): refused: plugin file " + file.string() +
                                  " is writable by its group (mode 0664) — anyone with write access to it can make "
                                  "estgraph run their code; fix: chmod go-w '" + file.string() +
                                  "' (or set ESTGRAPH_ALLOW_INSECURE_PLUGINS=1 to load it anyway)");
  fw::PluginRegistry registry({folder});
  EXPECT_TRUE(registry.names().empty());
  ASSERT_EQ(registry.refusals().size(), 1u);
  EXPECT_EQ(registry.refusals()[0].guessed_name, "sink.toy_csv");
  EXPECT_EQ(registry.insecure_warning(), "");
  // chmod go-w is the fix.
  fs::permissions(file, fs::perms(0644));
  EXPECT_EQ(fw::PluginRegistry({folder}).names(), std::vector<std::string>{"sink.toy_csv"});
}

TEST(PluginFileSecurity, TheOverrideVariableLoadsThemWithOneWarning) {
  const fs::path folder = plugin_folder("allowed", fs::perms(0777), {"sink_toy_csv.so", "filter_toy_kalman.so"},
                                        fs::perms(0666));
  AllowInsecurePlugins allow;
  fw::PluginRegistry registry({folder});
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"filter.toy_kalman", "sink.toy_csv"}));
  EXPECT_TRUE(registry.refusals().empty());
  const std::string warning = registry.insecure_warning();
  // One line naming the folder and each file, each once.
  EXPECT_EQ(warning, "ESTGRAPH_ALLOW_INSECURE_PLUGINS=1: loading plugins that anyone with write access could have "
                     "replaced: plugin file " + (folder / "filter_toy_kalman.so").string() + " is writable by " +
                     others_of(folder / "filter_toy_kalman.so") + " (mode 0666); plugin file " +
                     (folder / "sink_toy_csv.so").string() + " is writable by " + others_of(folder / "sink_toy_csv.so") +
                     " (mode 0666); plugin folder " + folder.string() + " is writable by " + others_of(folder) +
                     " (mode 0777)");
  EXPECT_EQ(warning.find('\n'), std::string::npos);
  // Any other value than 1 does not override.
  ::setenv(fw::kAllowInsecurePluginsVariable, "yes", 1);
  EXPECT_FALSE(fw::insecure_plugins_allowed());
  const fs::path other = plugin_folder("not_allowed", fs::perms(0777), {"sink_toy_csv.so"});
  EXPECT_TRUE(fw::PluginRegistry({other}).names().empty());
}

TEST(PluginFileSecurity, TheRuleForTheFoldersAbove) {
  // As for the plugin folder itself ...
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 0755, 0, 1000), "");
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 0777, 0, 1000), "is writable by group and others (mode 0777)");
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 0775, 1000, 1000, /*private_group=*/true), "");
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 0755, 1001, 1000), "is owned by uid 1001 (not you, uid 1000, nor root)");
  // ... except that a sticky folder (/tmp) may be writable by anyone: they cannot rename yours.
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 01777, 0, 1000), "");
  EXPECT_EQ(fw::plugin_ancestor_problem(S_IFDIR | 01777, 1001, 1000), "is owned by uid 1001 (not you, uid 1000, nor root)");
}

TEST(PluginFileSecurity, AWritableFolderAboveThePluginFolderIsRefusedWithTheFix) {
  // <work>/security/above_loose (0777) / plugins (0755) / sink_toy_csv.so (0644): whoever may
  // write above_loose can rename plugins/ and put their own folder in its place.
  const fs::path folder = plugin_folder("above_loose/plugins", fs::perms(0755), {"sink_toy_csv.so"});
  const fs::path above = folder.parent_path();
  fs::permissions(above, fs::perms(0777));
  give_shared_group(above);
  const std::string reason = "plugin folder " + folder.string() + " is inside " + above.string() +
                             ", which is writable by " + others_of(above) +
                             " (mode 0777) — anyone with write access to it can make estgraph run their code; fix: "
                             "chmod go-w '" + above.string() + "' (or set ESTGRAPH_ALLOW_INSECURE_PLUGINS=1 to load it "
                             "anyway)";
  fw::PluginRegistry registry({folder});
  EXPECT_TRUE(registry.names().empty());
  ASSERT_EQ(registry.refusals().size(), 1u);
  EXPECT_EQ(registry.refusals()[0].reason, reason);
  // The library named by its path: its folder is checked the same way.
  const fs::path file = folder / "sink_toy_csv.so";
  EXPECT_EQ(load_error(file), "plugin " + file.string() + " (sink.toy_csv): refused: " + reason);
  {
    AllowInsecurePlugins allow;
    fw::PluginRegistry allowed({folder});
    EXPECT_EQ(allowed.names(), std::vector<std::string>{"sink.toy_csv"});
    EXPECT_EQ(allowed.insecure_warning(), "ESTGRAPH_ALLOW_INSECURE_PLUGINS=1: loading plugins that anyone with write "
                                          "access could have replaced: " + reason.substr(0, reason.find(" — ")));
  }
  // chmod go-w is the fix (this folder's library was loaded above; a fresh one shows the fix).
  const fs::path fixed = plugin_folder("above_fixed/plugins", fs::perms(0755), {"sink_toy_csv.so"});
  fs::permissions(fixed.parent_path(), fs::perms(0777));
  EXPECT_TRUE(fw::PluginRegistry({fixed}).names().empty());
  fs::permissions(fixed.parent_path(), fs::perms(0755));
  EXPECT_EQ(fw::PluginRegistry({fixed}).names(), std::vector<std::string>{"sink.toy_csv"});
}

TEST(PluginFileSecurity, AStickyFolderAboveThePluginFolderIsAccepted) {
  const fs::path folder = plugin_folder("above_sticky/plugins", fs::perms(0755), {"sink_toy_csv.so"});
  fs::permissions(folder.parent_path(), fs::perms(01777));
  fw::PluginRegistry registry({folder});
  EXPECT_TRUE(registry.refusals().empty()) << registry.refusals()[0].reason;
  EXPECT_EQ(registry.names(), std::vector<std::string>{"sink.toy_csv"});
  EXPECT_EQ(registry.insecure_warning(), "");
  // The real /tmp (root's, 1777) is such a folder: a private folder of yours in it is safe.
  struct stat tmp {};
  if (::stat("/tmp", &tmp) != 0 || (tmp.st_mode & S_ISVTX) == 0 || tmp.st_uid != 0) GTEST_SKIP() << "/tmp is not root's sticky folder";
  const fs::path mine = fs::path("/tmp") / ("estgraph-plugin-folder-test-" + std::to_string(::getpid()));
  fs::create_directories(mine / "plugins");
  fs::permissions(mine, fs::perms(0755));
  fs::permissions(mine / "plugins", fs::perms(0755));
  EXPECT_EQ(fw::plugin_path_problem(mine / "plugins", "plugin folder"), "");
  fs::remove_all(mine);
}

/// The toy chain graph, with `plugin_paths` if given; validated against `registry`.
fw::Diagnostics validate_toy_chain(const fw::PluginRegistry& registry, const std::string& plugin_paths = "") {
  std::ifstream in(fs::path(ESTGRAPH_FRAMEWORK_GRAPHS) / "toy_chain.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!plugin_paths.empty()) text = "plugin_paths: " + plugin_paths + "\n" + text;
  fw::Diagnostics diagnostics;
  fw::Graph graph = fw::read_graph_text(text, "shadow.yaml", ESTGRAPH_FRAMEWORK_GRAPHS, diagnostics);
  fw::validate_graph(std::move(graph), registry, {}, diagnostics);
  return diagnostics;
}

TEST(PluginShadowing, TwoLibrariesOfOneNameAreAnErrorNamingBoth) {
  const fs::path mine = plugin_folder("shadowing", fs::perms(0755), {"filter_toy_kalman.so"});
  const fs::path good = fs::canonical(kPlugins / "good");
  fw::PluginRegistry registry({mine, good});  // e.g. a user's ESTGRAPH_PLUGIN_PATH before the shipped folder
  ASSERT_EQ(registry.providers("filter.toy_kalman").size(), 2u);
  EXPECT_EQ(registry.providers("sink.toy_csv").size(), 1u);
  const fw::Diagnostics diagnostics = validate_toy_chain(registry);
  EXPECT_EQ(diagnostics.error_count(), 1) << diagnostics.str();
  EXPECT_EQ(diagnostics.all()[0].str(),
            "shadow.yaml:8:20: error: node 'kf': plugin 'filter.toy_kalman' is provided by 2 libraries: " +
                (mine / "filter_toy_kalman.so").string() + " and " + (good / "filter_toy_kalman.so").string() +
                " (the first would shadow the others); name the one to use in the graph, e.g. 'plugin_paths: [" +
                (mine / "filter_toy_kalman.so").string() + "]', or remove the others");
}

TEST(PluginShadowing, TheGraphNamingTheLibraryOrItsFolderChoosesIt) {
  const fs::path mine = plugin_folder("chosen", fs::perms(0755), {"filter_toy_kalman.so"});
  const fs::path good = fs::canonical(kPlugins / "good");
  for (const fs::path& named : {mine / "filter_toy_kalman.so", mine}) {
    // The graph's plugin_paths come first in the search path (plugin_search_path).
    fw::PluginRegistry registry({named, good});
    const fw::Diagnostics diagnostics = validate_toy_chain(registry, "[" + named.string() + "]");
    EXPECT_FALSE(diagnostics.has_errors()) << named << "\n" << diagnostics.str();
    EXPECT_EQ(registry.find("filter.toy_kalman")->path(), mine / "filter_toy_kalman.so");
  }
  // A plugin_paths file that is not a plugin is refused with its path.
  const fs::path text = mine / "notes.so";
  std::ofstream(text) << "not a library";
  fw::PluginRegistry registry({text});
  ASSERT_EQ(registry.refusals().size(), 1u);
  EXPECT_EQ(registry.refusals()[0].reason, "plugin path " + text.string() +
                                               " is a file but not an estgraph plugin library (it exports no "
                                               "estgraph_plugin_handshake)");
}

TEST(PluginShadowing, ARefusedLibraryThatMayProvideAUsedNameIsAWarning) {
  const fs::path loose = plugin_folder("refused_shadow", fs::perms(0777), {"filter_toy_kalman.so"});
  fw::PluginRegistry registry({loose, kPlugins / "good"});
  const fw::Diagnostics diagnostics = validate_toy_chain(registry);
  EXPECT_FALSE(diagnostics.has_errors()) << diagnostics.str();
  EXPECT_NE(diagnostics.str().find("shadow.yaml:8:20: warning: node 'kf': plugin 'filter.toy_kalman' is taken from " +
                                   fs::canonical(kPlugins / "good" / "filter_toy_kalman.so").string() +
                                   "; another library that may provide it was refused: plugin folder " + loose.string() +
                                   " is writable by " + others_of(loose) + " (mode 0777)"),
            std::string::npos)
      << diagnostics.str();
}

// ---- libraries are opened only when a graph names them -------------------------------------

/// The loaded objects (the dynamic loader's own list) whose path starts with `folder`, sorted.
std::vector<fs::path> mapped_from(const fs::path& folder) {
  std::vector<fs::path> all;
  ::dl_iterate_phdr(
      [](struct dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0')
          static_cast<std::vector<fs::path>*>(out)->emplace_back(info->dlpi_name);
        return 0;
      },
      &all);
  std::vector<fs::path> inside;
  for (const fs::path& p : all)
    if (p.parent_path() == folder) inside.push_back(p);
  std::sort(inside.begin(), inside.end());
  return inside;
}

const std::vector<std::string> kGoodLibraries = {"filter_throwing.so",       "filter_toy_kalman.so", "filter_wrong_kind.so",
                                                 "learner_toy_drift.so",     "model_toy_random_walk.so",
                                                 "sink_toy_csv.so",          "source_toy_random.so",
                                                 "libnot_a_plugin.so"};

TEST(LazyLoading, OnlyTheLibrariesTheGraphNamesAreOpened) {
  const fs::path folder = plugin_folder("lazy", fs::perms(0755), kGoodLibraries);
  fw::PluginRegistry registry({folder});
  EXPECT_TRUE(registry.opened_files().empty());  // listing the folder opens nothing
  EXPECT_EQ(registry.guessed_names(),
            (std::vector<std::string>{"filter.throwing", "filter.toy_kalman", "filter.wrong_kind", "learner.toy_drift",
                                      "model.toy_random_walk", "sink.toy_csv", "source.toy_random"}));
  const fw::Diagnostics diagnostics = validate_toy_chain(registry);
  EXPECT_FALSE(diagnostics.has_errors()) << diagnostics.str();
  // toy_chain.yaml uses 4 of the 7 plugins.
  std::vector<fs::path> used;
  for (const char* file : {"filter_toy_kalman.so", "model_toy_random_walk.so", "sink_toy_csv.so", "source_toy_random.so"})
    used.push_back(folder / file);
  std::vector<fs::path> opened = registry.opened_files();
  std::sort(opened.begin(), opened.end());
  EXPECT_EQ(opened, used);
  // The dynamic loader agrees: the other 3 copies were never mapped.
  EXPECT_EQ(mapped_from(folder), used);
  // Listing every plugin (estgraph plugins) opens the rest; the shared library that is no
  // plugin is recognised from its symbol table and not opened.
  EXPECT_EQ(registry.names().size(), 7u);
  EXPECT_EQ(registry.opened_files().size(), 7u);
  EXPECT_TRUE(registry.refusals().empty());
  EXPECT_EQ(mapped_from(folder).size(), 7u);
}

/// A fresh folder with a copy of good/`library` named `file_name`.
fs::path renamed_copy(const std::string& folder_name, const std::string& library, const std::string& file_name) {
  const fs::path folder = plugin_folder(folder_name, fs::perms(0755), {});
  fs::copy_file(kPlugins / "good" / library, folder / file_name);
  fs::permissions(folder / file_name, fs::perms(0644));
  return folder;
}

TEST(LazyLoading, ALibraryWhoseFileNameIsNotItsPluginNameIsRefusedWithTheNameItNeeds) {
  const fs::path folder = renamed_copy("misnamed", "filter_toy_kalman.so", "filter_kalman_copy.so");
  const fs::path file = folder / "filter_kalman_copy.so";
  const std::string reason = "plugin " + file.string() + " (filter.kalman_copy): its manifest names plugin "
                             "'filter.toy_kalman', not the 'filter.kalman_copy' its file name says — rename the file "
                             "to filter_toy_kalman.so (estgraph finds a plugin's library by its file name and opens "
                             "only those a graph uses)";
  {
    fw::PluginRegistry registry({folder});
    EXPECT_EQ(registry.find("filter.kalman_copy"), nullptr);
    EXPECT_EQ(registry.unknown_plugin_message("filter.kalman_copy"),
              "plugin 'filter.kalman_copy' was found but refused: " + reason);
  }
  {
    // Asked for by its manifest name, which no file name suggests: the libraries are opened to
    // find it, and the message says where it is.
    fw::PluginRegistry registry({folder});
    EXPECT_EQ(registry.find("filter.toy_kalman"), nullptr);
    EXPECT_EQ(registry.unknown_plugin_message("filter.toy_kalman"),
              "plugin 'filter.toy_kalman' was found but refused: " + reason);
  }
  fw::PluginRegistry listed({folder});
  EXPECT_TRUE(listed.names().empty());
  ASSERT_EQ(listed.refusals().size(), 1u);
  EXPECT_EQ(listed.refusals()[0].reason, reason);
  EXPECT_EQ(listed.refusals()[0].manifest_name, "filter.toy_kalman");
  // Named explicitly as a file, it provides what its manifest says.
  fw::PluginRegistry named({file});
  ASSERT_NE(named.find("filter.toy_kalman"), nullptr);
  EXPECT_EQ(named.find("filter.toy_kalman")->path(), file);
}

TEST(LazyLoading, AFileNamedLikeAPluginThatIsNoneIsRefusedUnopened) {
  const fs::path folder = renamed_copy("impostor", "libnot_a_plugin.so", "sink_fake.so");
  fw::PluginRegistry registry({folder});
  EXPECT_EQ(registry.find("sink.fake"), nullptr);
  EXPECT_EQ(registry.unknown_plugin_message("sink.fake"),
            "plugin 'sink.fake' was found but refused: plugin " + (folder / "sink_fake.so").string() +
                " (sink.fake): not an estgraph plugin library (it exports no estgraph_plugin_handshake)");
  EXPECT_TRUE(registry.opened_files().empty());
  EXPECT_TRUE(mapped_from(folder).empty());
}

TEST(LazyLoading, ALooseLibraryIsRefusedWhenItsNameIsAskedFor) {
  // The permission check of a file runs when it is about to be opened, i.e. when a graph
  // names it; the folder's when it is listed (tested above).
  const fs::path folder = plugin_folder("lazy_loose_file", fs::perms(0755), {"sink_toy_csv.so", "filter_toy_kalman.so"},
                                        fs::perms(0646));
  fw::PluginRegistry registry({folder});
  EXPECT_EQ(registry.find("sink.toy_csv"), nullptr);
  const std::vector<fw::PluginRefusal> refused = registry.refusals_for("sink.toy_csv");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused[0].reason.find("refused: plugin file " + (folder / "sink_toy_csv.so").string() +
                                   " is writable by others (mode 0646)"),
            std::string::npos)
      << refused[0].reason;
  EXPECT_TRUE(registry.opened_files() == std::vector<fs::path>{folder / "sink_toy_csv.so"});
  EXPECT_TRUE(mapped_from(folder).empty());  // refused before dlopen
}

TEST(SearchPath, EnvironmentFoldersComeAfterTheGivenOnes) {
  ::setenv("ESTGRAPH_PLUGIN_PATH", "/env/a::/env/b", 1);
  const auto env = fw::environment_plugin_directories();
  ASSERT_EQ(env.size(), 2u);
  EXPECT_EQ(env[0], fs::path("/env/a"));
  EXPECT_EQ(env[1], fs::path("/env/b"));
  const auto path = fw::plugin_search_path({"/graph"}, {"/cli", "/graph"});
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], fs::path("/graph"));
  EXPECT_EQ(path[1], fs::path("/cli"));
  EXPECT_EQ(path[2], fs::path("/env/a"));
  EXPECT_EQ(path[3], fs::path("/env/b"));
  ::unsetenv("ESTGRAPH_PLUGIN_PATH");
  // The build tree's plugin folder is built in for executables of the build tree.
  const auto builtin = fw::builtin_plugin_directories();
  if (fs::is_directory(ESTGRAPH_BUILD_PLUGIN_DIR))
    EXPECT_NE(std::find(builtin.begin(), builtin.end(), fs::canonical(ESTGRAPH_BUILD_PLUGIN_DIR)), builtin.end());
}

}  // namespace
