#include "server/cli_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>

#include <nlohmann/json.hpp>

#include "api/btcpp_xml.hpp"
#include "api/lint_report.hpp"
#include "api/version.hpp"

namespace cbt::server {
namespace {

struct Input {
  std::string body;
  std::optional<Reply> refused;  // the 413 the server would send
  std::string error;             // unreadable
};

// Reads `path` ("-": standard input) up to `limit` bytes. A regular_only read (an included
// file, an --assume file) opens without blocking and refuses anything but a regular file: a
// FIFO or a device named by a document would otherwise block or never end.
Input read_input(const std::string& path, std::size_t limit, bool regular_only) {
  Input in;
  const int fd = path == "-" ? 0 : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (regular_only ? O_NONBLOCK : 0));
  if (fd < 0) {
    in.error = "cannot read " + path + ": " + std::strerror(errno);
    return in;
  }
  struct stat st {};
  const bool stated = ::fstat(fd, &st) == 0;
  if (stated && S_ISDIR(st.st_mode))
    in.error = "cannot read " + path + ": is a directory";
  else if (regular_only && (!stated || !S_ISREG(st.st_mode)))
    in.error = "cannot read " + path + ": not a regular file";
  char buf[65536];
  while (in.error.empty() && !in.refused) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) in.error = "cannot read " + path + ": " + std::strerror(errno);
    if (n <= 0) break;
    if (in.body.size() + static_cast<std::size_t>(n) > limit)
      in.refused = problem_reply(
          api::payload_too_large("the input is larger than " + std::to_string(limit) + " bytes (the limit)"));
    else
      in.body.append(buf, static_cast<std::size_t>(n));
  }
  if (fd != 0) ::close(fd);
  return in;
}

bool is_xml(const DocumentFile& file) {
  const std::string& p = file.path;
  return file.format == "btcpp" || (file.format.empty() && p.size() > 4 && p.compare(p.size() - 4, 4, ".xml") == 0);
}

int write_failed(int code) {
  std::cerr << "cbtreq: cannot write the output: " << std::strerror(errno ? errno : EIO) << "\n";
  return code;
}

}  // namespace

int usage_error(const std::string& message, const std::string& command) {
  std::cerr << "cbtreq: " << message << " (see cbtreq " << (command.empty() ? "" : command + " ") << "--help)\n";
  return kExitInvalid;
}

std::optional<std::string> load_document(const DocumentFile& file, const api::Limits& limits, int& exit,
                                         bool artifact) {
  const auto give = [artifact](const Reply& r) { return artifact ? emit_artifact(r) : emit(r); };
  Input in = read_input(file.path, limits.max_body_bytes, false);
  if (!in.error.empty()) {
    std::cerr << "cbtreq: " << in.error << "\n";
    exit = kExitInvalid;
    return std::nullopt;
  }
  if (in.refused) {
    exit = give(*in.refused);
    return std::nullopt;
  }
  if (!is_xml(file) && (!file.main_tree.empty() || !file.model.empty())) {
    exit = usage_error(std::string(file.model.empty() ? "--main-tree picks a <BehaviorTree> of" : "--model models") +
                           " a BehaviorTree.CPP XML file, and " + file.path +
                           " is read as JSON (a JSON document with \"btcpp_xml\" says it in \"main_tree\" or "
                           "\"btcpp_model\")",
                       "");
    return std::nullopt;
  }
  if (!is_xml(file)) return std::move(in.body);
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  if (!file.main_tree.empty()) fields["main_tree"] = file.main_tree;
  const std::string name = file.path == "-" ? "./-" : file.path;
  api::BtcppBody b = api::btcpp_body(
      in.body, name,
      [&](const std::string& path, std::string& error) {
        Input included = read_input(path, limits.max_body_bytes, true);
        error = included.refused ? "larger than the body limit" : included.error;
        return error.empty() ? std::optional<std::string>(std::move(included.body)) : std::nullopt;
      },
      fields, file.model);
  if (b.problem) {
    exit = give(problem_reply(*b.problem));
    return std::nullopt;
  }
  return std::move(b.body);
}

std::optional<std::string> assume_text(const std::string& value, std::string& error) {
  struct stat st {};
  if (::stat(value.c_str(), &st) != 0) return value;
  Input in = read_input(value, api::Limits{}.max_body_bytes, true);
  error = in.refused ? value + " is too large" : in.error;
  return error.empty() ? std::optional<std::string>(std::move(in.body)) : std::nullopt;
}

int emit(const Reply& r) {
  std::cout << r.body << std::flush;
  if (!std::cout) return write_failed(kExitInternal);
  if (!r.summary.empty()) std::cerr << "cbtreq: " << r.summary << "\n";
  return exit_code(r);
}

int emit_artifact(const Reply& r) {
  if (r.status == 200) return emit(r);
  std::cerr << r.body;
  if (!r.summary.empty()) std::cerr << "cbtreq: " << r.summary << "\n";
  std::cerr << std::flush;
  return exit_code(r);
}

namespace {

// Whether lint reports a finding: not an ignored code, and not an unused entry of a model that
// another file holds (a shared model is normal) unless asked.
bool reported(const nlohmann::ordered_json& f, const LintReport& report) {
  const std::string code = f["code"].get<std::string>();
  if (std::find(report.ignore.begin(), report.ignore.end(), code) != report.ignore.end()) return false;
  const bool unused_entry = code == "unused-action" || code == "unused-condition";
  return report.shared_model || !unused_entry || !f.contains("file");
}

// Which copies of a subtree's element a finding holds for, when the subtree is used more than once.
std::string copies_text(const nlohmann::ordered_json& f) {
  if (!f.contains("copies")) return "";
  const std::string n = std::to_string(f["copies"].get<int>());
  return f.contains("copy") ? " (copy " + std::to_string(f["copy"].get<int>()) + " of " + n + " of a subtree)"
                            : " (all " + n + " copies of a subtree)";
}

bool fails(const nlohmann::ordered_json& f, const LintReport& report) {
  if (report.fail_on == "never") return false;
  return report.fail_on == "warning" || api::severity_of(f["code"].get<std::string>()) == "error";
}

}  // namespace

int emit_findings(const Reply& r, const std::string& file, const LintReport& report) {
  if (r.status != 200) {
    const int code = emit(r);
    return code == kExitInternal ? 4 : code;
  }
  nlohmann::ordered_json kept = nlohmann::ordered_json::array();
  bool failing = false;
  for (const auto& f : r.document->at("diagnostics"))
    if (reported(f, report)) {
      failing = failing || fails(f, report);
      kept.push_back(f);
    }
  if (report.format == "json") {
    nlohmann::ordered_json shown = *r.document;
    shown["diagnostics"] = kept;
    std::cout << shown.dump(2) << "\n";
  } else if (report.format == "sarif") {
    std::cout << api::to_sarif(kept, file, api::version()).dump(2) << "\n";
  } else {
    for (const auto& f : kept)  // an XML node by its line, as compilers do
      std::cout << (f.contains("file") ? f["file"].get<std::string>() : file)
                << (f.contains("line") ? ":" + std::to_string(f["line"].get<int>())
                                       : ": " + f["pointer"].get<std::string>())
                << ": " << f["code"].get<std::string>() << ": " << f["reason"].get<std::string>() << copies_text(f)
                << "\n";
  }
  std::cout << std::flush;
  if (!std::cout) return write_failed(4);
  return failing ? 1 : 0;
}

}  // namespace cbt::server
