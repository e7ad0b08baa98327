// libFuzzer target: the daemon's whole configuration loader from bytes
// (daemon::load_app_config_text: YAML -> config::Map -> every component's parse_*_config).
//
// Contract (app_config.hpp, config/reader.hpp): a document is either loaded or rejected with
// a config::ConfigError naming the file and key; any other exception escaping the loader, a
// crash, a leak or an ASan/UBSan report is a finding. An uncaught exception reaches
// std::terminate, which libFuzzer reports as a crash with the input saved.
// Also checked: a loaded document keeps its name and text, and
// daemon::plan_reload() (SIGHUP path) against the shipped default never throws and rejects
// exactly the documents the loader rejects.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "twinsight/config/reader.hpp"
#include "twinsight/daemon/app_config.hpp"

namespace {

namespace daemon = twinsight::daemon;

const daemon::AppConfig& running() {
  static const daemon::AppConfig c = daemon::load_app_config_text(
      daemon::embedded_default_config(), daemon::kEmbeddedConfigName);
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool loaded = false;
  try {
    const daemon::AppConfig c = daemon::load_app_config_text(text, "fuzz.yaml");
    FUZZ_CHECK(c.file == "fuzz.yaml");
    FUZZ_CHECK(c.document_yaml == text);
    loaded = true;
  } catch (const twinsight::config::ConfigError& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind("fuzz.yaml", 0) == 0);  // the message names the file first
  }
  const daemon::ReloadPlan plan = daemon::plan_reload(running(), text, "fuzz.yaml");
  FUZZ_CHECK((plan.outcome == daemon::ReloadPlan::Outcome::kRejected) == !loaded);
  if (plan.outcome == daemon::ReloadPlan::Outcome::kRejected) {
    FUZZ_CHECK(!plan.error.empty());
  } else if (plan.outcome == daemon::ReloadPlan::Outcome::kApply) {
    FUZZ_CHECK(plan.config != nullptr);
  }
  return 0;
}
