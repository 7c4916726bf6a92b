#include "papercraft/core/output_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <system_error>

#include "papercraft/core/error.hpp"

namespace fs = std::filesystem;

namespace papercraft {

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_))
        throw IoError("cannot create output folder '" + dir_.string() + "': " + ec.message());
    for (int attempt = 0;; ++attempt) {
        staging_ = dir_ / (".papercraft-tmp-" + std::to_string(::getpid()) + "-" +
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
    const fs::path path = staged(name);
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
