#include "papercraft/core/output_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

#include <algorithm>
#include <fstream>
#include <system_error>

#include "papercraft/core/error.hpp"

namespace fs = std::filesystem;

namespace papercraft {

namespace {

constexpr const char* kStagingPrefix = ".papercraft-tmp-";

// Removes the staging folders in `dir` of runs whose process is gone (stopped by a second
// Ctrl-C, killed, or crashed): ".papercraft-tmp-<pid>-<n>" with no process <pid>.
void remove_stale_staging(const fs::path& dir) {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(kStagingPrefix, 0) != 0 || !it->is_directory(ec)) continue;
        const std::string rest = name.substr(std::char_traits<char>::length(kStagingPrefix));
        const size_t dash = rest.find('-');
        if (dash == 0 || dash == std::string::npos ||
            rest.find_first_not_of("0123456789") != dash)
            continue;
        const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
        if (pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
            stale.push_back(it->path());
    }
    for (const fs::path& p : stale) fs::remove_all(p, ec);
}

}  // namespace

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_))
        throw IoError("cannot create output folder '" + dir_.string() + "': " + ec.message());
    remove_stale_staging(dir_);
    for (int attempt = 0;; ++attempt) {
        staging_ = dir_ / (kStagingPrefix + std::to_string(::getpid()) + "-" +
                           std::to_string(attempt));
        if (fs::create_directory(staging_, ec)) break;
        if (ec || attempt > 100)
            throw IoError("cannot create a staging folder in '" + dir_.string() +
                          "': " + (ec ? ec.message() : std::string("name clash")));
    }
}

OutputDir::~OutputDir() {
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

fs::path OutputDir::staged(const std::string& name) {
    if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
    return staging_ / name;
}

void OutputDir::write(const std::string& name, const std::function<void(std::ostream&)>& writer) {
    staged(name);
    write_staged(name, writer);
}

void OutputDir::write_staged(const std::string& name,
                             const std::function<void(std::ostream&)>& writer) const {
    PAPERCRAFT_ASSERT(std::find(names_.begin(), names_.end(), name) != names_.end(),
                      "output '" + name + "' written before it was staged");
    const fs::path path = staging_ / name;
    std::ofstream out(path, std::ios::binary);
    if (!out) throw IoError("cannot write '" + path.string() + "'");
    writer(out);
    out.flush();
    if (!out) throw IoError("failed writing '" + (dir_ / name).string() + "' (disk full?)");
}

void OutputDir::commit() {
    for (const std::string& name : names_) {
        std::error_code ec;
        fs::rename(staging_ / name, dir_ / name, ec);
        if (ec) throw IoError("cannot move '" + name + "' into '" + dir_.string() + "': " + ec.message());
    }
    committed_ = true;
}

}  // namespace papercraft
