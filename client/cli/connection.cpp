#include "connection.hpp"

#include <openssl/evp.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "io/result_summary.hpp"

namespace crater::cli {

std::string read_small_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + path);
  std::string text(64 * 1024 + 1, '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(file.gcount()));
  if (text.size() > 64 * 1024) throw std::runtime_error(path + " is too large");
  return text;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

FetchOutcome fetch_to_file(Connection& connection, const std::string& id, const std::filesystem::path& out) {
  FetchOutcome outcome;
  grpc::ClientContext context;
  connection.prepare(context, false);
  v1::FetchResultRequest request;
  request.set_id(id);
  auto reader = connection.stub().FetchResult(&context, request);
  const std::filesystem::path partial = out.string() + ".part";
  std::ofstream file(partial, std::ios::binary | std::ios::trunc);
  if (!file) {
    outcome.damage = "cannot write " + partial.string();
    reader->Finish();
    return outcome;
  }
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> digest(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  EVP_DigestInit_ex(digest.get(), EVP_sha256(), nullptr);
  v1::ResultChunk chunk;
  std::uint64_t written = 0, total = 0;
  std::string expected;
  bool in_order = true;
  while (reader->Read(&chunk)) {
    if (chunk.offset() != written) in_order = false;
    total = chunk.total_size();
    expected = chunk.sha256();
    file.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
    EVP_DigestUpdate(digest.get(), chunk.data().data(), chunk.data().size());
    written += chunk.data().size();
  }
  outcome.status = reader->Finish();
  file.close();
  std::error_code ignored;
  if (!outcome.status.ok()) {
    std::filesystem::remove(partial, ignored);
    return outcome;
  }
  unsigned char bytes[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(digest.get(), bytes, &length);
  for (unsigned int i = 0; i < length; ++i) {
    char pair[3];
    std::snprintf(pair, sizeof pair, "%02x", bytes[i]);
    outcome.sha256 += pair;
  }
  outcome.bytes = written;
  if (!file || !in_order || written != total || outcome.sha256 != expected) {
    std::filesystem::remove(partial, ignored);
    char text[200];
    std::snprintf(text, sizeof text, "the received result is damaged (%llu of %llu bytes, sha256 %s)",
                  static_cast<unsigned long long>(written), static_cast<unsigned long long>(total),
                  outcome.sha256 == expected ? "matches" : "differs");
    outcome.damage = text;
    return outcome;
  }
  std::filesystem::rename(partial, out);
  try {
    write_xdmf_beside(out.string());  // DESIGN §5: ParaView opens what a fetch leaves
  } catch (const std::exception&) {
    // The result itself is whole and checked; a missing XDMF costs only the viewer.
  }
  return outcome;
}

}  // namespace crater::cli
