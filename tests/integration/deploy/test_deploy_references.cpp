// Everything the container files name exists: docker/Dockerfile's COPY sources, the programs it
// installs (each built by a CMake target in the folder it is taken from), its entry point and
// health-check program; deploy/docker-compose*.yml's mounted host paths, named volumes, commands
// (installed by the Dockerfile) and the configuration files their arguments name.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Program name -> build-tree path, from the Dockerfile's install loop.
std::map<std::string, std::string> installed_programs(const std::string& dockerfile) {
  std::map<std::string, std::string> out;
  const std::regex path(R"(((?:services|tools)/[A-Za-z0-9_/-]+/(mmeloc-[a-z-]+)))");
  for (std::sregex_iterator it(dockerfile.begin(), dockerfile.end(), path), end; it != end; ++it) {
    out[(*it)[2]] = (*it)[1];
  }
  return out;
}

std::vector<fs::path> compose_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator("deploy")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("docker-compose", 0) == 0 && e.path().extension() == ".yml") {
      files.push_back(e.path());
    }
  }
  return files;
}

}  // namespace

TEST(DeployReferences, DockerfileCopiesOnlyWhatExists) {
  const std::string text = read("docker/Dockerfile");
  ASSERT_FALSE(text.empty());
  std::istringstream lines(text);
  std::string line;
  int copies = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("COPY ", 0) != 0 || line.find("--from=") != std::string::npos) continue;
    std::istringstream words(line.substr(5));
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    ASSERT_GE(args.size(), 2u) << line;
    for (std::size_t i = 0; i + 1 < args.size(); ++i) {
      EXPECT_TRUE(fs::exists(args[i])) << "COPY source missing: " << args[i];
      ++copies;
    }
  }
  EXPECT_GE(copies, 8);
  EXPECT_TRUE(fs::exists("docker/entrypoint.sh"));
  EXPECT_NE(text.find("USER 10001:10001"), std::string::npos) << "the image must not run as root";
  EXPECT_NE(text.find("HEALTHCHECK"), std::string::npos);
  EXPECT_NE(text.find("AS build"), std::string::npos);
  EXPECT_NE(text.find("AS runtime"), std::string::npos);
}

TEST(DeployReferences, EveryInstalledProgramIsBuiltByATargetInItsFolder) {
  const auto programs = installed_programs(read("docker/Dockerfile"));
  ASSERT_GE(programs.size(), 8u);
  for (const auto& [name, path] : programs) {
    const fs::path dir = fs::path(path).parent_path();
    const std::string cmake = read(dir / "CMakeLists.txt");
    EXPECT_NE(cmake.find("NAME " + name), std::string::npos)
        << name << ": no target in " << (dir / "CMakeLists.txt").string();
  }
  // The image's health check and entry point use installed programs.
  EXPECT_TRUE(programs.count("mmeloc-topic"));
}

TEST(DeployReferences, ComposeFilesNameOnlyExistingPathsAndInstalledPrograms) {
  const auto programs = installed_programs(read("docker/Dockerfile"));
  const auto files = compose_files();
  ASSERT_GE(files.size(), 2u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const YAML::Node c = YAML::LoadFile(file.string());
    std::set<std::string> named_volumes;
    if (c["volumes"]) {
      for (const auto& v : c["volumes"]) named_volumes.insert(v.first.as<std::string>());
    }
    const YAML::Node services = c["services"];
    ASSERT_TRUE(services.IsMap());
    std::set<std::string> pads;
    for (const auto& kv : services) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node s = kv.second;
      const YAML::Node cmd = s["command"];
      ASSERT_TRUE(cmd.IsSequence()) << name;
      const std::string program = cmd[0].as<std::string>();
      EXPECT_TRUE(programs.count(program) || program == "fastdds")
          << name << ": " << program << " is not installed by docker/Dockerfile";
      for (const auto& arg : cmd) {
        const std::string a = arg.as<std::string>();
        if (a.rfind("config/", 0) == 0) {
          EXPECT_TRUE(fs::is_regular_file(a)) << name << ": " << a;
        }
      }
      for (const auto& v : s["volumes"]) {
        const std::string spec = v.as<std::string>();
        const std::string host = spec.substr(0, spec.find(':'));
        if (spec.find(":/etc/mmeloc/security:ro") != std::string::npos) {
          // The secure profile's certificates: made per airport by make-certs.sh, never committed
          // (private keys); the compose file names make-certs.sh's documented output folder.
          EXPECT_EQ(host, "../deploy/security/out") << name;
          EXPECT_TRUE(fs::is_regular_file("deploy/security/make-certs.sh"));
        } else if (host.rfind("../", 0) == 0 || host.rfind("./", 0) == 0) {
          EXPECT_TRUE(fs::exists(file.parent_path() / host)) << name << ": " << host;
        } else {
          EXPECT_TRUE(named_volumes.count(host)) << name << ": undeclared volume " << host;
        }
      }
      if (s["depends_on"]) {
        for (const auto& d : s["depends_on"]) {
          EXPECT_TRUE(services[d.as<std::string>()]) << name << " depends on a missing service";
        }
      }
      EXPECT_EQ(s["ipc"].as<std::string>(), "host") << name;
      if (name.rfind("pad-", 0) == 0) pads.insert(name.substr(4, name.find('-', 4) - 4));
    }
    EXPECT_GE(pads.size(), 2u) << "at least two pads";
  }
}
