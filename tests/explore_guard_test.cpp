// The explorer's guard (src/explore/guard.h): the token, the Host and Origin checks, the file
// root and the JSON request bodies, each with the requests a hostile page would send.
#include "explore/guard.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using rm::explore::BadRequest;
using rm::explore::FileRoot;
using rm::explore::PathRefused;

// The message of the exception `f` throws, or "" (and a failure) when it throws none.
template <typename Exception, typename F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception was thrown";
  return "";
}

TEST(ExploreGuardToken, Is32LowercaseHexCharactersAndNeverRepeats) {
  std::set<std::string> seen;
  std::set<char> characters;
  for (int i = 0; i < 1000; ++i) {
    const std::string token = rm::explore::newToken();
    ASSERT_EQ(token.size(), 32u) << token;
    for (const char c : token) {
      ASSERT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << token;
      characters.insert(c);
    }
    seen.insert(token);
  }
  EXPECT_EQ(seen.size(), 1000u);
  // 32000 random hex digits use all 16 (a constant or badly formatted part would not).
  EXPECT_EQ(characters.size(), 16u);
}

TEST(ExploreGuardToken, MatchesOnlyTheSameToken) {
  const std::string token = rm::explore::newToken();
  EXPECT_TRUE(rm::explore::tokenMatches(token, token));
  EXPECT_TRUE(rm::explore::tokenMatches(token, std::string(token)));
  EXPECT_FALSE(rm::explore::tokenMatches(token, ""));
  EXPECT_FALSE(rm::explore::tokenMatches(token, token.substr(0, 31)));
  EXPECT_FALSE(rm::explore::tokenMatches(token, token + "0"));
  std::string lastDiffers = token;
  lastDiffers.back() = lastDiffers.back() == '0' ? '1' : '0';
  EXPECT_FALSE(rm::explore::tokenMatches(token, lastDiffers));
  std::string firstDiffers = token;
  firstDiffers.front() = firstDiffers.front() == '0' ? '1' : '0';
  EXPECT_FALSE(rm::explore::tokenMatches(token, firstDiffers));
  EXPECT_FALSE(rm::explore::tokenMatches("", ""));
  EXPECT_FALSE(rm::explore::tokenMatches("", "x"));
  // A NUL inside is one more character to compare, not the end of the string.
  EXPECT_FALSE(rm::explore::tokenMatches(std::string("ab\0d", 4), std::string("ab\0c", 4)));
}

TEST(ExploreGuardHost, AcceptsTheLoopbackNamesWithThePort) {
  const auto policy = rm::explore::localHostPolicy(8123, "");
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "127.0.0.1:8123"));
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "localhost:8123"));
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "LocalHost:8123"));
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "[::1]:8123"));
}

TEST(ExploreGuardHost, RefusesOtherNamesPortsAndShapes) {
  const auto policy = rm::explore::localHostPolicy(8123, "");
  for (const char* host : {"evil.com:8123",
                           "127.0.0.1.evil.com:8123",
                           "localhost.evil.com:8123",
                           "127.0.0.1",
                           "localhost",
                           "127.0.0.1:8124",
                           "127.0.0.1:80",
                           "127.0.0.1:08123",
                           "127.0.0.1:8123 ",
                           " 127.0.0.1:8123",
                           "localhost.:8123",
                           "127.0.0.2:8123",
                           "[::1]",
                           "::1:8123",
                           "0.0.0.0:8123",
                           "127.0.0.1:8123@evil.com",
                           "evil.com:8123#127.0.0.1:8123",
                           "",
                           ":8123",
                           "127.0.0.1:"}) {
    EXPECT_FALSE(rm::explore::hostAllowed(policy, host)) << host;
  }
}

TEST(ExploreGuardHost, PortEightyMayBeLeftOutAsBrowsersDo) {
  const auto policy = rm::explore::localHostPolicy(80, "");
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "127.0.0.1"));
  EXPECT_TRUE(rm::explore::hostAllowed(policy, "localhost:80"));
  EXPECT_FALSE(rm::explore::hostAllowed(policy, "evil.com"));
  EXPECT_FALSE(rm::explore::hostAllowed(policy, "evil.com:80"));
}

TEST(ExploreGuardHost, AConcreteListenAddressIsAddedEveryInterfaceIsNot) {
  auto names = [](const std::string& listen) {
    return rm::explore::localHostPolicy(9000, listen).names;
  };
  const std::vector<std::string> loopback{"127.0.0.1", "localhost", "[::1]"};
  EXPECT_EQ(names(""), loopback);
  EXPECT_EQ(names("0.0.0.0"), loopback);
  EXPECT_EQ(names("::"), loopback);
  EXPECT_EQ(names("[::]"), loopback);
  EXPECT_EQ(names("127.0.0.1"), loopback);
  EXPECT_EQ(names("::1"), loopback);

  const auto lan = rm::explore::localHostPolicy(9000, "192.168.1.5");
  EXPECT_TRUE(rm::explore::hostAllowed(lan, "192.168.1.5:9000"));
  EXPECT_TRUE(rm::explore::hostAllowed(lan, "127.0.0.1:9000"));
  EXPECT_FALSE(rm::explore::hostAllowed(lan, "192.168.1.6:9000"));
  const auto all = rm::explore::localHostPolicy(9000, "0.0.0.0");
  EXPECT_FALSE(rm::explore::hostAllowed(all, "0.0.0.0:9000"));
  EXPECT_FALSE(rm::explore::hostAllowed(all, "192.168.1.5:9000"));
  const auto v6 = rm::explore::localHostPolicy(9000, "FE80::1");
  EXPECT_TRUE(rm::explore::hostAllowed(v6, "[fe80::1]:9000"));
}

TEST(ExploreGuardOrigin, AcceptsNoOriginAndTheServersOwn) {
  const auto policy = rm::explore::localHostPolicy(8123, "");
  EXPECT_TRUE(rm::explore::originAllowed(policy, ""));
  EXPECT_TRUE(rm::explore::originAllowed(policy, "http://127.0.0.1:8123"));
  EXPECT_TRUE(rm::explore::originAllowed(policy, "http://localhost:8123"));
  EXPECT_TRUE(rm::explore::originAllowed(policy, "http://[::1]:8123"));
}

TEST(ExploreGuardOrigin, RefusesEveryOtherOrigin) {
  const auto policy = rm::explore::localHostPolicy(8123, "");
  for (const char* origin :
       {"null", "https://127.0.0.1:8123", "http://evil.com:8123", "http://evil.com",
        "http://127.0.0.1.evil.com:8123", "http://127.0.0.1", "http://127.0.0.1:8124",
        "http://127.0.0.1:8123/", "127.0.0.1:8123", "file://", "ws://127.0.0.1:8123",
        "http://127.0.0.1:8123.evil.com", " http://127.0.0.1:8123"}) {
    EXPECT_FALSE(rm::explore::originAllowed(policy, origin)) << origin;
  }
}

// A fresh folder, removed afterwards, served as the root; outside it, a secret file.
class ExploreGuardFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "rm-guard-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    base_ = pattern;
    dir_ = base_ / "root";
    fs::create_directory(dir_);
    write(base_ / "secret.yaml", "secret: 1\n");
    write(dir_ / "scene.yaml", "camera: {}\n");
  }
  void TearDown() override { fs::remove_all(base_); }

  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }
  FileRoot root() const { return FileRoot(dir_); }

  fs::path base_, dir_;
};

TEST_F(ExploreGuardFiles, TheRootIsCanonicalAndMustBeAFolder) {
  EXPECT_EQ(FileRoot(dir_ / "." / ".." / "root").root(), fs::canonical(dir_));
  EXPECT_THROW(FileRoot(dir_ / "scene.yaml"), std::runtime_error);
  EXPECT_THROW(FileRoot(dir_ / "missing"), std::runtime_error);
}

TEST_F(ExploreGuardFiles, AGoodFileIsRead) {
  EXPECT_EQ(root().forReading("scene.yaml"), fs::canonical(dir_ / "scene.yaml"));
  EXPECT_EQ(root().forReading("./scene.yaml"), fs::canonical(dir_ / "scene.yaml"));
  fs::create_directories(dir_ / "a" / "b");
  write(dir_ / "a" / "b" / "deep.yaml", "x: 1\n");
  EXPECT_EQ(root().forReading("a/b/deep.yaml"), fs::canonical(dir_ / "a/b/deep.yaml"));
}

TEST_F(ExploreGuardFiles, TraversalAndAbsolutePathsAreRefused) {
  const std::string rootText = root().root().string();
  EXPECT_EQ(messageOf<PathRefused>([&] { root().forReading("../secret.yaml"); }),
            "'../secret.yaml' is outside the folder the explorer serves (" + rootText + ")");
  fs::create_directory(dir_ / "a");
  for (const char* path :
       {"a/../../secret.yaml", "a/../scene.yaml", "..", "a/..", "/etc/passwd", "//etc/passwd"}) {
    EXPECT_THROW(root().forReading(path), PathRefused) << path;
    EXPECT_THROW(root().forWriting(path), PathRefused) << path;
  }
  EXPECT_NE(messageOf<PathRefused>([&] {
              root().forReading("/etc/passwd");
            }).find("'/etc/passwd' is outside the folder the explorer serves"),
            std::string::npos);
}

TEST_F(ExploreGuardFiles, MalformedPathsAreRefused) {
  const std::string nul("scene.yaml\0.png", 15);
  EXPECT_NE(messageOf<PathRefused>([&] { root().forReading(nul); }).find("control character"),
            std::string::npos);
  EXPECT_NE(messageOf<PathRefused>([&] { root().forWriting(nul); }).find("'scene.yaml\\x00.png'"),
            std::string::npos);
  for (const std::string& path :
       {std::string(""), std::string("a\\..\\secret.yaml"), std::string("scene\n.yaml"),
        std::string("scene\x7f.yaml"), std::string(1025, 'a'), std::string(".hidden.yaml"),
        std::string(".git/config"), std::string("a/.ssh/id_rsa")}) {
    EXPECT_THROW(root().forReading(path), PathRefused) << path;
    EXPECT_THROW(root().forWriting(path), PathRefused) << path;
  }
  // 1024 bytes pass the checks of the text (and then do not exist).
  std::string longest;
  while (longest.size() < 1020) longest += "abcd/";
  longest += "a.ya";
  ASSERT_EQ(longest.size(), 1024u);
  EXPECT_NE(messageOf<PathRefused>([&] { root().forReading(longest); }).find("does not exist"),
            std::string::npos);
}

TEST_F(ExploreGuardFiles, LinksLeadingOutAreRefusedForReading) {
  fs::create_symlink("/etc/passwd", dir_ / "passwd.yaml");
  fs::create_symlink(base_ / "secret.yaml", dir_ / "secret.yaml");
  fs::create_symlink("/dev/null", dir_ / "null.yaml");
  fs::create_directory_symlink(base_, dir_ / "up");
  for (const char* path : {"passwd.yaml", "secret.yaml", "null.yaml", "up/secret.yaml"}) {
    EXPECT_NE(messageOf<PathRefused>([&] {
                root().forReading(path);
              }).find("leads outside the folder the explorer serves"),
              std::string::npos)
        << path;
  }
}

TEST_F(ExploreGuardFiles, ALinkInsideIsReadButNeverWrittenThrough) {
  fs::create_symlink("scene.yaml", dir_ / "link.yaml");
  EXPECT_EQ(root().forReading("link.yaml"), fs::canonical(dir_ / "scene.yaml"));
  EXPECT_NE(messageOf<PathRefused>([&] { root().forWriting("link.yaml"); }).find("symbolic link"),
            std::string::npos);
  fs::create_symlink(dir_ / "nowhere.yaml", dir_ / "dangling.yaml");
  EXPECT_THROW(root().forWriting("dangling.yaml"), PathRefused);
  EXPECT_THROW(root().forReading("dangling.yaml"), PathRefused);
}

TEST_F(ExploreGuardFiles, FoldersPipesAndDevicesAreRefused) {
  fs::create_directory(dir_ / "folder.yaml");
  ASSERT_EQ(::mkfifo((dir_ / "pipe.yaml").c_str(), 0600), 0);
  EXPECT_NE(messageOf<PathRefused>([&] { root().forReading("folder.yaml"); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(
      messageOf<PathRefused>([&] { root().forReading("pipe.yaml"); }).find("is not a regular file"),
      std::string::npos);
  EXPECT_THROW(root().forWriting("folder.yaml"), PathRefused);
  EXPECT_THROW(root().forWriting("pipe.yaml"), PathRefused);
  EXPECT_THROW(root().forReading("."), PathRefused);
  EXPECT_THROW(root().forWriting("."), PathRefused);
  EXPECT_THROW(root().forWriting("renders/"), PathRefused);
}

TEST_F(ExploreGuardFiles, MissingAndTooLargeFilesAreRefusedForReading) {
  EXPECT_NE(messageOf<PathRefused>([&] {
              root().forReading("missing.yaml");
            }).find("'missing.yaml' does not exist"),
            std::string::npos);
  EXPECT_THROW(root().forReading("scene.yaml/x"), PathRefused);
  EXPECT_NE(messageOf<PathRefused>([&] {
              root().forReading("scene.yaml", 4);
            }).find("is 11 bytes; the explorer reads at most 4"),
            std::string::npos);
  EXPECT_NO_THROW(root().forReading("scene.yaml", 11));
}

TEST_F(ExploreGuardFiles, WritingANewOrExistingFileInTheRoot) {
  EXPECT_EQ(root().forWriting("new.yaml"), root().root() / "new.yaml");
  EXPECT_FALSE(fs::exists(dir_ / "new.yaml"));  // only checked, not made
  EXPECT_EQ(root().forWriting("scene.yaml"), root().root() / "scene.yaml");
  fs::create_directory(dir_ / "scenes");
  EXPECT_EQ(root().forWriting("scenes/a.yaml"), root().root() / "scenes" / "a.yaml");
}

TEST_F(ExploreGuardFiles, OnlyTheRendersFolderIsCreated) {
  EXPECT_EQ(root().forWriting("renders/a.png"), root().root() / "renders" / "a.png");
  EXPECT_TRUE(fs::is_directory(dir_ / "renders"));
  EXPECT_NE(messageOf<PathRefused>([&] {
              root().forWriting("other/a.png");
            }).find("the folder 'other' does not exist"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "other"));
  EXPECT_THROW(root().forWriting("renders/sub/a.png"), PathRefused);
  EXPECT_FALSE(fs::exists(dir_ / "renders" / "sub"));
  EXPECT_THROW(root().forWriting("scene.yaml/a.png"), PathRefused);
}

TEST_F(ExploreGuardFiles, WritingIntoAFolderLinkedOutIsRefused) {
  fs::create_directory_symlink(base_, dir_ / "renders");
  EXPECT_NE(
      messageOf<PathRefused>([&] { root().forWriting("renders/a.png"); }).find("leads outside"),
      std::string::npos);
  fs::create_directory(dir_ / "real");
  fs::create_directory_symlink(dir_ / "real", dir_ / "alias");
  EXPECT_EQ(root().forWriting("alias/a.png"), root().root() / "real" / "a.png");
}

TEST_F(ExploreGuardFiles, RelativeNames) {
  EXPECT_EQ(root().relativeName(root().root() / "renders" / "a.png"), "renders/a.png");
  EXPECT_EQ(root().relativeName("renders/a.png"), "renders/a.png");
  EXPECT_EQ(root().relativeName(root().forReading("scene.yaml")), "scene.yaml");
  EXPECT_THROW(root().relativeName(base_ / "secret.yaml"), PathRefused);
  EXPECT_THROW(root().relativeName("../secret.yaml"), PathRefused);
  EXPECT_THROW(root().relativeName("/etc/passwd"), PathRefused);
}

TEST_F(ExploreGuardFiles, ListsMatchingFilesSortedToTheDepthAsked) {
  fs::create_directories(dir_ / "renders");
  fs::create_directories(dir_ / "a" / "b" / "c" / "d");
  write(dir_ / "renders" / "b.png", "");
  write(dir_ / "renders" / "C.PNG", "");
  write(dir_ / "notes.txt", "");
  write(dir_ / "a" / "b" / "c" / "three.yaml", "");
  write(dir_ / "a" / "b" / "c" / "d" / "four.yaml", "");
  write(dir_ / ".hidden.yaml", "");
  fs::create_directories(dir_ / ".git");
  write(dir_ / ".git" / "x.yaml", "");
  fs::create_directory(dir_ / "dir.yaml");
  ASSERT_EQ(::mkfifo((dir_ / "pipe.yaml").c_str(), 0600), 0);
  fs::create_symlink("scene.yaml", dir_ / "inside.yaml");
  fs::create_symlink(base_ / "secret.yaml", dir_ / "outside.yaml");
  fs::create_directory_symlink(base_, dir_ / "up");
  write(dir_ / "bad\nname.yaml", "");

  const std::vector<std::string> expected{"a/b/c/three.yaml", "inside.yaml", "renders/C.PNG",
                                          "renders/b.png", "scene.yaml"};
  EXPECT_EQ(root().list({".yaml", "png"}, 3), expected);
  EXPECT_EQ(root().list({".yaml"}, 0), (std::vector<std::string>{"inside.yaml", "scene.yaml"}));
  EXPECT_EQ(root().list({".exr"}, 3), std::vector<std::string>{});
}

TEST_F(ExploreGuardFiles, ListsAtMostAThousandNames) {
  for (int i = 1000; i < 2010; ++i) write(dir_ / (std::to_string(i) + ".yaml"), "");
  const auto names = root().list({".yaml"}, 3);
  ASSERT_EQ(names.size(), 1000u);
  EXPECT_EQ(names.front(), "1000.yaml");
  EXPECT_EQ(names.back(), "1999.yaml");
}

TEST(ExploreGuardJson, AValidBodyIsParsedAndAnEmptyOneIsAnObject) {
  const json body = rm::explore::parseRequestBody(R"({"fov": 40, "edits": [{"key": "a"}]})");
  EXPECT_EQ(body["fov"], 40);
  EXPECT_EQ(body["edits"][0]["key"], "a");
  EXPECT_EQ(rm::explore::parseRequestBody(""), json::object());
  EXPECT_EQ(rm::explore::parseRequestBody(" \r\n"), json::object());
}

TEST(ExploreGuardJson, MalformedBodiesAre400) {
  for (const char* body : {"{", "{\"a\": }", "not json", "{\"a\": 1} x", "{'a': 1}",
                           "{\"a\": \"\xff\"}", "{\"a\": NaN}"}) {
    try {
      rm::explore::parseRequestBody(body);
      ADD_FAILURE() << body;
    } catch (const BadRequest& e) {
      EXPECT_EQ(e.status, 400) << body;
      EXPECT_EQ(std::string(e.what()).rfind("the request body is not JSON: ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
    }
  }
  EXPECT_NE(messageOf<BadRequest>([] {
              rm::explore::parseRequestBody("[1, 2]");
            }).find("must be a JSON object"),
            std::string::npos);
}

TEST(ExploreGuardJson, ATooLongBodyIs413) {
  const std::string body = "{\"a\": \"" + std::string(1 << 20, 'x') + "\"}";
  try {
    rm::explore::parseRequestBody(body);
    ADD_FAILURE();
  } catch (const BadRequest& e) {
    EXPECT_EQ(e.status, 413);
  }
  try {
    rm::explore::parseRequestBody("{\"a\": 1}", 4);
    ADD_FAILURE();
  } catch (const BadRequest& e) {
    EXPECT_EQ(e.status, 413);
  }
}

TEST(ExploreGuardJson, DeepNestingIsRefusedWithoutCrashing) {
  for (const char* open : {"[", "{\"a\":"}) {
    std::string deep = "{\"x\":";
    for (int i = 0; i < 10000; ++i) deep += open;
    EXPECT_NE(messageOf<BadRequest>([&] {
                rm::explore::parseRequestBody(deep);
              }).find("nested more than 32 levels"),
              std::string::npos);
  }
  // 32 levels are fine: the object and 31 lists.
  const std::string ok = "{\"x\":" + std::string(31, '[') + std::string(31, ']') + "}";
  EXPECT_NO_THROW(rm::explore::parseRequestBody(ok));
  const std::string tooDeep = "{\"x\":" + std::string(32, '[') + std::string(32, ']') + "}";
  EXPECT_THROW(rm::explore::parseRequestBody(tooDeep), BadRequest);
}

TEST(ExploreGuardJson, TooManyValuesAndTooLongStringsAreRefused) {
  std::string many = "{\"a\": [0";
  for (int i = 0; i < 100000; ++i) many += ",0";
  many += "]}";
  EXPECT_NE(messageOf<BadRequest>([&] {
              rm::explore::parseRequestBody(many);
            }).find("more than 100000 values"),
            std::string::npos);
  const std::string longString = "{\"a\": \"" + std::string((1 << 20) + 1, 'x') + "\"}";
  const std::string message =
      messageOf<BadRequest>([&] { rm::explore::parseRequestBody(longString, 2 << 20); });
  EXPECT_NE(message.find("a string longer than"), std::string::npos) << message;
}

TEST(ExploreGuardJson, FieldHelpersNameTheFieldAndWhatWasExpected) {
  const json body = rm::explore::parseRequestBody(
      R"({"fov": 40.5, "name": "a.yaml", "position": [1, -2, 3.5], "text": "x",
          "short": [1, 2], "mixed": [1, "2", 3], "huge": 1e12, "flag": true,
          "big": [0, 0, -2e9]})");
  EXPECT_EQ(rm::explore::numberField(body, "fov"), 40.5);
  EXPECT_EQ(rm::explore::stringField(body, "name"), "a.yaml");
  EXPECT_EQ(rm::explore::vec3Field(body, "position"), (std::array<double, 3>{1, -2, 3.5}));

  auto message = [&](auto f) { return messageOf<BadRequest>(f); };
  EXPECT_EQ(message([&] { rm::explore::vec3Field(body, "text"); }),
            "'text': expected a list of 3 numbers, got a string");
  EXPECT_EQ(message([&] { rm::explore::vec3Field(body, "short"); }),
            "'short': expected a list of 3 numbers, got a list of 2 values");
  EXPECT_EQ(message([&] { rm::explore::vec3Field(body, "mixed"); }),
            "'mixed': expected a list of 3 numbers, got a string as item 2");
  EXPECT_EQ(message([&] { rm::explore::vec3Field(body, "big"); }),
            "'big' item 3: expected a number between -1e9 and 1e9, got -2e+09");
  EXPECT_EQ(message([&] { rm::explore::numberField(body, "name"); }),
            "'name': expected a number, got a string");
  EXPECT_EQ(message([&] { rm::explore::numberField(body, "flag"); }),
            "'flag': expected a number, got true");
  EXPECT_EQ(message([&] { rm::explore::numberField(body, "huge"); }),
            "'huge': expected a number between -1e9 and 1e9, got 1e+12");
  // JSON text cannot spell them (the parser refuses 1e999), but a body built in code can hold them.
  EXPECT_EQ(message([] { rm::explore::parseRequestBody(R"({"a": 1e999})"); }),
            "the request body is not JSON: number overflow parsing '1e999'");
  const json odd{{"inf", std::numeric_limits<double>::infinity()},
                 {"nan", std::numeric_limits<double>::quiet_NaN()},
                 {"v", {1.0, -std::numeric_limits<double>::infinity(), 0.0}}};
  EXPECT_EQ(message([&] { rm::explore::numberField(odd, "inf"); }),
            "'inf': expected a number between -1e9 and 1e9, got inf");
  EXPECT_EQ(message([&] { rm::explore::numberField(odd, "nan"); }),
            "'nan': expected a number between -1e9 and 1e9, got nan");
  EXPECT_EQ(message([&] { rm::explore::vec3Field(odd, "v"); }),
            "'v' item 2: expected a number between -1e9 and 1e9, got -inf");
  EXPECT_EQ(message([&] { rm::explore::numberField(body, "missing"); }),
            "'missing' is missing: expected a number");
  EXPECT_EQ(message([&] { rm::explore::stringField(body, "fov"); }),
            "'fov': expected a string, got a number");
  EXPECT_EQ(message([&] { rm::explore::stringField(json::array(), "fov"); }),
            "the request body must be a JSON object ({...}), not a list of 0 values");
  try {
    rm::explore::numberField(body, "name");
  } catch (const BadRequest& e) {
    EXPECT_EQ(e.status, 400);
  }
}

}  // namespace
