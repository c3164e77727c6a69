#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

std::string compose(const std::string& source, const std::string& path,
                    const std::string& problem) {
  std::string out;
  if (!source.empty()) out += source + ": ";
  if (!path.empty()) out += path + ": ";
  return out + problem;
}

}  // namespace

InputError::InputError(std::string source, std::string path, const std::string& problem)
    : Error(compose(source, path, problem)), source_(std::move(source)), path_(std::move(path)) {}

}  // namespace auvplan
