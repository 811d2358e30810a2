// SPDX-License-Identifier: Apache-2.0
// The smallest C++ client of driftlab's pipe protocol: it answers the hello
// and every estimate request with the start pose and ignores the readings.
// `driftlab bench` measures the protocol's throughput with it; it is also a
// template for an estimator in C++ that runs as its own process.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

// The value of "key": in a line driftlab wrote (its keys are unique and flat
// for every message but the hello).
std::string field(const char* line, const char* key) {
  const char* at = std::strstr(line, key);
  if (!at) return {};
  at += std::strlen(key);
  const char* end = at;
  while (*end && *end != ',' && *end != '}') ++end;
  return std::string(at, end);
}

}  // namespace

int main() {
  char* line = nullptr;
  std::size_t capacity = 0;
  std::string start = "[0,0,0]";
  while (getline(&line, &capacity, stdin) > 0) {
    if (std::strncmp(line, "{\"type\":\"estimate\"", 18) == 0) {
      std::printf("{\"type\":\"estimate\",\"seq\":%s,\"pose\":%s}\n", field(line, "\"seq\":").c_str(), start.c_str());
      std::fflush(stdout);
    } else if (std::strncmp(line, "{\"type\":\"end\"", 13) == 0) {
      break;
    } else if (std::strstr(line, "\"type\":\"hello\"")) {
      const char* at = std::strstr(line, "\"start\":{");
      if (at) {
        start = "[" + field(at, "\"x_m\":") + "," + field(at, "\"y_m\":") + "," + field(at, "\"theta_rad\":") + "]";
      }
      std::printf("{\"type\":\"ready\",\"protocol\":1}\n");
      std::fflush(stdout);
    }
  }
  std::free(line);
  return 0;
}
