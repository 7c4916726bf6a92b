#pragma once
/// All-or-nothing output: files are written into a hidden staging folder inside the output
/// folder and moved into place only when the whole run succeeded (DESIGN §11: no partial
/// output on failure, earlier outputs kept).

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace papercraft {

class OutputDir {
public:
    /// Creates `dir` if missing and a fresh staging folder in it. Throws IoError.
    explicit OutputDir(std::filesystem::path dir);
    /// Removes the staging folder and whatever is in it unless commit() ran.
    ~OutputDir();
    OutputDir(const OutputDir&) = delete;
    OutputDir& operator=(const OutputDir&) = delete;

    /// Path in the staging folder where the output `name` is to be written.
    std::filesystem::path staged(const std::string& name);
    /// Writes `name` through a stream callback into the staging folder. Throws IoError.
    void write(const std::string& name, const std::function<void(std::ostream&)>& writer);
    /// The same for a name already staged; changes nothing else, so several threads may call
    /// it at once. Throws IoError.
    void write_staged(const std::string& name,
                      const std::function<void(std::ostream&)>& writer) const;
    /// Moves every staged file into the output folder (each by an atomic rename).
    void commit();

    const std::filesystem::path& dir() const { return dir_; }
    /// Names of the staged files, in the order they were first staged.
    const std::vector<std::string>& names() const { return names_; }

private:
    std::filesystem::path dir_;
    std::filesystem::path staging_;
    std::vector<std::string> names_;
    bool committed_ = false;
};

}  // namespace papercraft
