// The airport description: every shipped description loads; the commands it yields are the
// services' real command lines; mistakes are reported at their key; the compose text is YAML
// with one service per (pad, service).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mmeloc/config/reader.hpp>
#include <mmeloc/launcher/airport.hpp>

namespace fs = std::filesystem;
namespace launcher = mmeloc::launcher;

namespace {

const std::string kMinimal = R"(version: 1
name: t
domain_id: 7
pad_defaults:
  pad_config: config/pads/pad_A.yaml
  calibration: config/calibration/pad_default.yaml
  services:
    - {name: tracker}
    - {name: radar-driver, extra_args: ["--duration", "${d}"]}
vars:
  - {name: d, value: "3"}
pads:
  - {id: A}
  - {id: B, pad_config: config/pads/pad_B.yaml}
airport_services:
  - {name: recorder}
)";

const launcher::ServiceSpec& find(const std::vector<launcher::ServiceSpec>& v,
                                  const std::string& label) {
  auto it = std::find_if(v.begin(), v.end(), [&](const auto& s) { return s.label() == label; });
  if (it == v.end()) throw std::runtime_error("no service " + label);
  return *it;
}

std::string error_of(const std::string& text) {
  try {
    launcher::parse_airport_string(text, "bad.yaml");
  } catch (const mmeloc::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LauncherAirport, EveryShippedDescriptionLoadsAndNamesExistingFiles) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator("config/airport")) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    const launcher::Airport a = launcher::load_airport(entry.path().string());
    EXPECT_FALSE(a.pads.empty());
    for (const auto& s : a.services) {
      for (const auto& f : s.files) EXPECT_TRUE(fs::is_regular_file(f)) << s.label() << ": " << f;
    }
  }
  EXPECT_GE(n, 3);
}

TEST(LauncherAirport, PadServicesGetTheirPadDomainAndSharedFiles) {
  // GIVEN two pads with default services WHEN parsed THEN each pad's tracker runs with that pad's
  // identity file, the calibration, and --pad/--domain overrides.
  const auto a = launcher::parse_airport_string(kMinimal, "t.yaml");
  const auto& t = find(a.services, "B/tracker");
  const std::vector<std::string> expected{
      "--config", "config/tracker/tracker.yaml", "--pad-config", "config/pads/pad_B.yaml",
      "--calibration", "config/calibration/pad_default.yaml", "--pad", "B", "--domain", "7"};
  EXPECT_EQ(t.args, expected);
  EXPECT_EQ(t.executable, "services/tracker/node/mmeloc-tracker");
  EXPECT_EQ(t.image_command, "mmeloc-tracker");
  const auto& r = find(a.services, "A/radar-driver");
  EXPECT_EQ(r.args.back(), "3");  // ${d} from vars
  EXPECT_EQ(r.args[r.args.size() - 2], "--duration");
  EXPECT_TRUE(r.devices.empty());  // not a hardware pad
  const auto& rec = find(a.services, "airport/recorder");
  EXPECT_EQ(rec.args.front(), "record");
  EXPECT_EQ(a.services.size(), 5u);
  EXPECT_EQ(a.services.front().label(), "airport/recorder");  // airport services start first
}

TEST(LauncherAirport, VarsOverrideAndSelectionByPad) {
  const auto a = launcher::parse_airport_string(kMinimal, "t.yaml", {{"d", "9"}});
  EXPECT_EQ(find(a.services, "B/radar-driver").args.back(), "9");
  const auto only_b = a.select({"B"}, false);
  ASSERT_EQ(only_b.size(), 2u);
  EXPECT_EQ(only_b[0].pad, "B");
  EXPECT_EQ(only_b[1].pad, "B");
  EXPECT_THROW(a.select({"Z"}, true), std::invalid_argument);
  EXPECT_THROW(launcher::parse_airport_string(kMinimal, "t.yaml", {{"nope", "1"}}),
               mmeloc::config::ConfigError);
}

TEST(LauncherAirport, DiscoveryServerAndStatisticsBecomeEnvironmentAndAServerProcess) {
  std::string text = kMinimal;
  text.replace(text.find("domain_id: 7\n"), 13,
               "domain_id: 7\nstatistics: true\ndiscovery: {mode: discovery-server, "
               "address: 10.0.0.5, port: 11999}\n");
  const auto a = launcher::parse_airport_string(text, "t.yaml");
  const auto env = a.environment();
  EXPECT_EQ(env.at("ROS_DISCOVERY_SERVER"), "10.0.0.5:11999");
  EXPECT_NE(env.at("FASTDDS_STATISTICS").find("PHYSICAL_DATA_TOPIC"), std::string::npos);
  const auto& server = find(a.services, "airport/discovery-server");
  EXPECT_EQ(server.executable, "fastdds");
  const std::vector<std::string> args{"discovery", "-i", "0", "-l", "10.0.0.5", "-p", "11999"};
  EXPECT_EQ(server.args, args);
  EXPECT_EQ(a.services.front().label(), "airport/discovery-server");  // before every client
  // Multicast: no environment at all.
  EXPECT_TRUE(launcher::parse_airport_string(kMinimal, "t.yaml").environment().empty());
}

TEST(LauncherAirport, MistakesAreReportedAtTheirKey) {
  std::string dup = kMinimal;
  dup.replace(dup.find("  - {id: B"), 10, "  - {id: A");
  EXPECT_NE(error_of(dup).find("listed twice"), std::string::npos) << error_of(dup);

  std::string unknown = kMinimal;
  unknown.replace(unknown.find("{name: tracker}"), 15, "{name: trakcer}");
  EXPECT_NE(error_of(unknown).find("unknown service 'trakcer'"), std::string::npos);

  std::string bad_pad = kMinimal;
  bad_pad.replace(bad_pad.find("{id: A}"), 7, "{id: \"A*\"}");
  EXPECT_NE(error_of(bad_pad).find("pads"), std::string::npos);

  std::string recorder_on_pad = kMinimal;
  recorder_on_pad.replace(recorder_on_pad.find("{name: tracker}"), 15, "{name: recorder}");
  EXPECT_NE(error_of(recorder_on_pad).find("airport_services"), std::string::npos);

  std::string bad_interval = kMinimal + "start_interval_s: -1\n";
  EXPECT_NE(error_of(bad_interval).find("start_interval_s"), std::string::npos)
      << error_of(bad_interval);
  EXPECT_DOUBLE_EQ(launcher::parse_airport_string(kMinimal + "start_interval_s: 0.5\n", "t.yaml")
                       .start_interval_s,
                   0.5);
  EXPECT_DOUBLE_EQ(launcher::parse_airport_string(kMinimal, "t.yaml").start_interval_s, 0.0);

  std::string typo_key = kMinimal + "statstics: true\n";
  EXPECT_NE(error_of(typo_key).find("statstics"), std::string::npos);
}

TEST(LauncherAirport, ComposeHasOneServicePerPadServiceWithSharedMemorySettings) {
  std::string text = kMinimal;
  text.replace(text.find("pads:\n  - {id: A}"), 17, "pads:\n  - {id: A, hardware: true}");
  const auto a = launcher::parse_airport_string(text, "t.yaml");
  const YAML::Node c = YAML::Load(launcher::generate_compose(a, {.pads = {}, .with_airport = true, .config_dir = "../config", .description_path = "t.yaml"}));
  const YAML::Node s = c["services"];
  ASSERT_TRUE(s.IsMap());
  EXPECT_EQ(s.size(), 5u);
  for (const auto& kv : s) {
    EXPECT_EQ(kv.second["network_mode"].as<std::string>(), "host");
    EXPECT_EQ(kv.second["ipc"].as<std::string>(), "host");
    EXPECT_EQ(kv.second["user"].as<std::string>(), "10001:10001");
    EXPECT_EQ(kv.second["logging"]["options"]["max-size"].as<std::string>(), "10m");
  }
  const YAML::Node radar_a = s["pad-A-radar-driver"];
  ASSERT_TRUE(radar_a["devices"]);
  EXPECT_EQ(radar_a["devices"][0].as<std::string>(), "/dev/ttyACM0:/dev/ttyACM0");
  EXPECT_FALSE(s["pad-B-radar-driver"]["devices"]);  // B is not a hardware pad
  EXPECT_EQ(s["pad-B-tracker"]["command"][0].as<std::string>(), "mmeloc-tracker");
  EXPECT_EQ(s["pad-B-tracker"]["environment"]["MMELOC_HEALTH_INSTANCE"].as<std::string>(),
            "B/tracker");
  EXPECT_TRUE(c["volumes"]["recordings"]);
}

// GIVEN the secure profile (security: {dir: ...}) WHEN parsed THEN every mmE-Loc service (pad and
// airport level) gets --security-dir with the folder, custom programs do not, and compose mounts
// the folder read-only at one path that the services are pointed to.
TEST(LauncherAirport, SecureProfileGivesEveryServiceTheCertificatesFolder) {
  std::string text = kMinimal + "security: {dir: \"${certs}\"}\n";
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("vars:\n", "vars:\n  - {name: certs, value: deploy/security/out}\n");
  replace("    - {name: tracker}\n", "    - {name: tracker}\n    - {name: probe, executable: /bin/true}\n");
  const auto a = launcher::parse_airport_string(text, "t.yaml", {{"certs", "/srv/certs"}});
  EXPECT_EQ(a.security_dir, "/srv/certs");
  for (const auto& s : a.services) {
    SCOPED_TRACE(s.label());
    const auto flag = std::find(s.args.begin(), s.args.end(), "--security-dir");
    if (s.name == "probe") {
      EXPECT_EQ(flag, s.args.end());
      EXPECT_FALSE(s.secure);
      continue;
    }
    ASSERT_NE(flag, s.args.end());
    ASSERT_NE(flag + 1, s.args.end());
    EXPECT_EQ(*(flag + 1), "/srv/certs");
    EXPECT_TRUE(s.secure);
  }
  // The recorder takes it on its record sub-command: after "record" in its arguments.
  const auto& rec = find(a.services, "airport/recorder");
  EXPECT_LT(std::find(rec.args.begin(), rec.args.end(), "record") - rec.args.begin(),
            std::find(rec.args.begin(), rec.args.end(), "--security-dir") - rec.args.begin());

  const YAML::Node c = YAML::Load(launcher::generate_compose(
      a, {.pads = {}, .with_airport = true, .config_dir = "../config", .description_path = "t"}));
  const YAML::Node tracker = c["services"]["pad-A-tracker"];
  const auto cmd = tracker["command"].as<std::vector<std::string>>();
  const auto flag = std::find(cmd.begin(), cmd.end(), "--security-dir");
  ASSERT_NE(flag, cmd.end());
  EXPECT_EQ(*(flag + 1), launcher::kContainerSecurityDir);
  bool mounted = false;
  for (const auto& v : tracker["volumes"]) {
    mounted |= v.as<std::string>() == std::string("/srv/certs:") + launcher::kContainerSecurityDir + ":ro";
  }
  EXPECT_TRUE(mounted);
  EXPECT_EQ(tracker["environment"]["MMELOC_SECURITY_DIR"].as<std::string>(),
            launcher::kContainerSecurityDir);  // the image's health check reads it
  EXPECT_FALSE(c["services"]["pad-A-probe"]["volumes"].size() > 1);
}

// GIVEN the secure profile and a folder with only some of the files WHEN checked THEN exactly the
// missing ones are named: shared CA/governance once, and per instance its certificate, key and
// permissions (pad A's tracker and the airport's recorder here).
TEST(LauncherAirport, SecureProfileNamesEveryMissingCertificate) {
  const fs::path dir = fs::path(testing::TempDir()) / "launcher-certs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "identity_A_tracker.pem",
                        "identity_A_tracker.key", "permissions_A_tracker.p7s"}) {
    std::ofstream(dir / f) << "x";
  }
  const std::string text = kMinimal + "security: {dir: " + dir.string() + "}\n";
  const auto a = launcher::parse_airport_string(text, "t.yaml");
  const auto only_a = a.select({"A"}, true);
  std::vector<std::string> missing = launcher::missing_security_files(a, only_a);
  std::vector<std::string> expected;
  for (const char* f : {"governance.p7s", "identity_A_radar-driver.pem", "identity_A_radar-driver.key",
                        "permissions_A_radar-driver.p7s", "identity_airport_recorder.pem",
                        "identity_airport_recorder.key", "permissions_airport_recorder.p7s"}) {
    expected.push_back((dir / f).string());
  }
  std::sort(missing.begin(), missing.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(missing, expected);
  // Without the profile nothing is needed.
  EXPECT_TRUE(launcher::missing_security_files(launcher::parse_airport_string(kMinimal, "t.yaml"),
                                               only_a)
                  .empty());
  fs::remove_all(dir);
}
