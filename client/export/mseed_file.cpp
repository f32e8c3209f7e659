// SPDX-License-Identifier: Apache-2.0
#include "export/mseed_file.hpp"

#include <libmseed.h>

#include <cmath>
#include <cstring>

namespace ldem::cli {
namespace {

void append_record(char* record, int length, void* out) {
  static_cast<std::string*>(out)->append(record, std::size_t(length));
}

void copy_code(char* field, std::size_t size, const std::string& code) {
  std::memset(field, 0, size);
  std::strncpy(field, code.c_str(), size - 1);
}

}  // namespace

Result<std::string> mseed_file(const std::vector<Trace>& traces,
                               const std::vector<SeedName>& names) {
  std::string out;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const Trace& t = traces[i];
    MSRecord* msr = msr_init(nullptr);
    if (msr == nullptr) return Status(StatusCode::kInternal, "libmseed: cannot allocate a record");
    copy_code(msr->network, sizeof msr->network, names[i].network);
    copy_code(msr->station, sizeof msr->station, names[i].station);
    copy_code(msr->location, sizeof msr->location, names[i].location);
    copy_code(msr->channel, sizeof msr->channel, names[i].channel);
    msr->dataquality = 'D';
    msr->starttime = hptime_t(std::llround(t.begin * HPTMODULUS));
    msr->samprate = 1 / t.delta;
    msr->reclen = 4096;
    msr->encoding = DE_FLOAT64;
    msr->byteorder = 1;
    std::vector<double> samples = t.samples;  // libmseed takes a non-const buffer
    msr->datasamples = samples.data();
    msr->numsamples = std::int64_t(samples.size());
    msr->sampletype = 'd';
    blkt_100_s rate{};
    rate.samprate = float(1 / t.delta);
    std::int64_t packed = 0;
    const bool added =
        msr_addblockette(msr, reinterpret_cast<char*>(&rate), sizeof rate, 100, 0) != nullptr;
    const int records = added ? msr_pack(msr, append_record, &out, &packed, 1, 0) : -1;
    msr->datasamples = nullptr;  // ours, not libmseed's to free
    msr_free(&msr);
    if (records < 0 || packed != std::int64_t(samples.size())) {
      return Status(StatusCode::kInternal, "libmseed could not pack the trace of " + t.station);
    }
  }
  return out;
}

}  // namespace ldem::cli
