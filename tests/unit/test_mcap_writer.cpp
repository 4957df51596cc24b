// The MCAP writer against the specification (foxglove/mcap website/docs/spec/index.md): CRC-32 of known strings,
// small records byte for byte as computed by hand from the spec's tables, and a whole file walked record by record
// by a reader written here from the spec (offsets, indexes, CRCs, statistics).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "tandem/io/mcap_writer.hpp"
#include "temp_dir.hpp"

namespace {

using namespace tandem::io;
using tandem::test_support::TempDir;

std::string bytes(std::initializer_list<int> b) {
  std::string s;
  for (int x : b) s.push_back(static_cast<char>(x));
  return s;
}
std::string le(std::uint64_t v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

// Bit by bit, straight from the definition (reflected polynomial 0xEDB88320): the truth for the sliced table.
std::uint32_t crc32_bitwise(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return ~c;
}

TEST(McapCrc, KnownValues) {
  EXPECT_EQ(mcap::crc32(""), 0u);
  EXPECT_EQ(mcap::crc32("123456789"), 0xCBF43926u);  // the check value of CRC-32/ISO-HDLC
  EXPECT_EQ(mcap::crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(mcap::crc32("a"), 0xE8B7BE43u);
}

TEST(McapCrc, SlicedEqualsBitwiseAndContinues) {
  std::mt19937 rng(7);
  std::string data(1000, '\0');
  for (char& c : data) c = static_cast<char>(rng() & 0xFF);
  for (std::size_t from : {0u, 1u, 3u, 7u}) {
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 500u, 993u}) {
      const std::string s = data.substr(from, n);
      EXPECT_EQ(mcap::crc32(s), crc32_bitwise(s)) << from << " " << n;
    }
  }
  const std::string a = data.substr(0, 333), b = data.substr(333);
  EXPECT_EQ(mcap::crc32(b, mcap::crc32(a)), mcap::crc32(data));
}

TEST(McapRecords, HeaderFooterDataEndSummaryOffsetByHand) {
  std::string out;
  mcap::record::header(out, "", "ab");
  // opcode 0x01, length 4 + 0 + 4 + 2 = 10, profile "" (u32 0), library "ab" (u32 2, 'a', 'b')
  EXPECT_EQ(out, bytes({0x01, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 'a', 'b'}));
  out.clear();
  mcap::record::footer(out, 0x0102, 0x0304, 0xA1B2C3D4u);
  EXPECT_EQ(out, bytes({0x02, 20, 0, 0, 0, 0, 0, 0, 0, 0x02, 0x01, 0, 0, 0, 0, 0, 0, 0x04, 0x03, 0, 0, 0, 0, 0, 0,
                        0xD4, 0xC3, 0xB2, 0xA1}));
  out.clear();
  mcap::record::data_end(out, 0x12345678u);
  EXPECT_EQ(out, bytes({0x0F, 4, 0, 0, 0, 0, 0, 0, 0, 0x78, 0x56, 0x34, 0x12}));
  out.clear();
  mcap::record::summary_offset(out, 0x08, 0x10, 0x20);
  EXPECT_EQ(out, bytes({0x0E, 17, 0, 0, 0, 0, 0, 0, 0, 0x08, 0x10, 0, 0, 0, 0, 0, 0, 0, 0x20, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(McapRecords, SchemaChannelMessageByHand) {
  std::string out;
  mcap::record::schema(out, 2, "S", "jsonschema", "{}");
  // id u16, name "S", encoding "jsonschema", data as u32-length-prefixed bytes: 2 + 5 + 14 + 6 = 27
  EXPECT_EQ(out, bytes({0x03, 27, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 0, 0, 'S', 10, 0, 0, 0}) + "jsonschema" +
                     bytes({2, 0, 0, 0, '{', '}'}));
  out.clear();
  mcap::record::channel(out, 1, 2, "/t", "json", {{"k", "v"}});
  // id, schema_id, topic, encoding, map<string,string> with u32 byte length 4+1+4+1 = 10: 2+2+6+8+14 = 32
  EXPECT_EQ(out, bytes({0x04, 32, 0, 0, 0, 0, 0, 0, 0, 1, 0, 2, 0, 2, 0, 0, 0, '/', 't', 4, 0, 0, 0}) + "json" +
                     bytes({10, 0, 0, 0, 1, 0, 0, 0, 'k', 1, 0, 0, 0, 'v'}));
  out.clear();
  mcap::record::message(out, 3, 1, 0x0102, 0x0304, "hi");
  // channel u16, sequence u32, log_time, publish_time, data without a length: 2+4+8+8+2 = 24
  EXPECT_EQ(out, bytes({0x05, 24, 0, 0, 0, 0, 0, 0, 0, 3, 0, 1, 0, 0, 0}) + le(0x0102, 8) + le(0x0304, 8) + "hi");
}

TEST(McapRecords, ChunkMessageIndexChunkIndexStatisticsByHand) {
  std::string out;
  mcap::record::chunk(out, 5, 9, "abc");
  // start, end, uncompressed_size, uncompressed_crc, compression "", records with a u64 length: 8*3+4+4+8+3 = 43
  EXPECT_EQ(out, bytes({0x06, 43, 0, 0, 0, 0, 0, 0, 0}) + le(5, 8) + le(9, 8) + le(3, 8) + le(mcap::crc32("abc"), 4) +
                     le(0, 4) + le(3, 8) + "abc");
  out.clear();
  mcap::record::message_index(out, 7, {{5, 0}, {9, 40}});
  // channel, Array<Tuple<u64, u64>> with a u32 byte length: 2 + 4 + 32 = 38
  EXPECT_EQ(out, bytes({0x07, 38, 0, 0, 0, 0, 0, 0, 0, 7, 0, 32, 0, 0, 0}) + le(5, 8) + le(0, 8) + le(9, 8) + le(40, 8));
  out.clear();
  mcap::record::ChunkIndex ci;
  ci.start_time = 5;
  ci.end_time = 9;
  ci.chunk_start_offset = 100;
  ci.chunk_length = 52;
  ci.message_index_offsets = {{7, 152}};
  ci.message_index_length = 47;
  ci.records_size = 3;
  mcap::record::chunk_index(out, ci);
  // 8*4 + map (4 + 10) + 8 + compression (4) + 8 + 8 = 74
  EXPECT_EQ(out, bytes({0x08, 74, 0, 0, 0, 0, 0, 0, 0}) + le(5, 8) + le(9, 8) + le(100, 8) + le(52, 8) + le(10, 4) +
                     le(7, 2) + le(152, 8) + le(47, 8) + le(0, 4) + le(3, 8) + le(3, 8));
  out.clear();
  mcap::record::Statistics st;
  st.message_count = 4;
  st.schema_count = 1;
  st.channel_count = 2;
  st.chunk_count = 1;
  st.start_time = 5;
  st.end_time = 9;
  st.channel_message_counts = {{1, 3}, {2, 1}};
  mcap::record::statistics(out, st);
  // 8 + 2 + 4*4 + 8 + 8 + map (4 + 20) = 66
  EXPECT_EQ(out, bytes({0x0B, 66, 0, 0, 0, 0, 0, 0, 0}) + le(4, 8) + le(1, 2) + le(2, 4) + le(0, 4) + le(0, 4) +
                     le(1, 4) + le(5, 8) + le(9, 8) + le(20, 4) + le(1, 2) + le(3, 8) + le(2, 2) + le(1, 8));
}

// --- A reader of whole files, from the spec -------------------------------------------------------------------

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
std::uint64_t rd(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s.at(at + static_cast<std::size_t>(i)));
  return v;
}
struct Rec {
  std::size_t at;  // offset of the opcode
  int op;
  std::string body;
};
/// The records of s from `from` to `to`, each opcode + u64 length + content.
std::vector<Rec> records(const std::string& s, std::size_t from, std::size_t to) {
  std::vector<Rec> out;
  while (from < to) {
    const std::uint64_t len = rd(s, from + 1, 8);
    out.push_back({from, static_cast<unsigned char>(s[from]), s.substr(from + 9, len)});
    from += 9 + len;
  }
  EXPECT_EQ(from, to);
  return out;
}

TEST(McapWriter, FileIsChunkedIndexedAndSummarisedAsTheSpecSays) {
  TempDir tmp;
  const auto path = tmp.path() / "t.mcap";
  {
    mcap::Writer::Options o;
    o.chunk_bytes = 200;  // a few messages per chunk: several chunks
    mcap::Writer w(path, o);
    const auto s1 = w.add_schema("A", "jsonschema", R"({"type":"object"})");
    const auto s2 = w.add_schema("B", "jsonschema", R"({"type":"object"})");
    EXPECT_EQ(w.add_channel(s1, "/a", "json"), 1);
    EXPECT_EQ(w.add_channel(s2, "/b", "json"), 2);
    EXPECT_EQ(w.add_channel(s2, "/c", "json"), 3);
    for (int k = 0; k < 20; ++k) {
      w.write(1, 1000u * k, "{\"k\":" + std::to_string(k) + "}");
      w.write(2, 1000u * k, "{\"b\":" + std::to_string(k) + "}");
      if (k % 5 == 0) w.write(3, 1000u * k + 1, "{}");
    }
    w.close();
    EXPECT_EQ(w.message_count(), 44u);
  }
  const std::string f = slurp(path);
  ASSERT_GT(f.size(), 16u);
  ASSERT_EQ(f.substr(0, 8), std::string(mcap::kMagic));
  ASSERT_EQ(f.substr(f.size() - 8), std::string(mcap::kMagic));
  // Footer: the last record before the magic, of fixed size 9 + 20.
  const std::size_t footer_at = f.size() - 8 - 29;
  ASSERT_EQ(f[footer_at], 0x02);
  const std::uint64_t summary_start = rd(f, footer_at + 9, 8), offsets_start = rd(f, footer_at + 17, 8);
  EXPECT_EQ(rd(f, footer_at + 25, 4), mcap::crc32(f.substr(summary_start, footer_at + 25 - summary_start)));

  // Data section: Header, then chunks each followed by message indexes, then Data End.
  const auto data = records(f, 8, summary_start);
  ASSERT_EQ(data.front().op, 0x01);
  ASSERT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(rd(data.back().body, 0, 4), mcap::crc32(f.substr(0, data.back().at)));
  std::map<std::uint64_t, const Rec*> chunks;  // by offset
  int chunk_count = 0, messages = 0;
  std::map<int, std::uint64_t> last_time;
  for (std::size_t i = 1; i + 1 < data.size(); ++i) {
    const Rec& r = data[i];
    if (r.op == 0x07) {
      EXPECT_TRUE(data[i - 1].op == 0x06 || data[i - 1].op == 0x07) << "message index not after its chunk";
      continue;
    }
    ASSERT_EQ(r.op, 0x06) << "only chunks and their indexes in the data section";
    ++chunk_count;
    chunks[r.at] = &r;
    const std::uint64_t size = rd(r.body, 16, 8);
    EXPECT_EQ(rd(r.body, 28, 4), 0u);  // compression ""
    const std::string inner = r.body.substr(40);
    ASSERT_EQ(rd(r.body, 32, 8), size);
    ASSERT_EQ(inner.size(), size);
    EXPECT_EQ(rd(r.body, 24, 4), mcap::crc32(inner));
    std::uint64_t lo = ~0ull, hi = 0;
    for (const Rec& m : records(inner, 0, inner.size())) {
      if (m.op != 0x05) continue;
      ++messages;
      const int ch = static_cast<int>(rd(m.body, 0, 2));
      const std::uint64_t t = rd(m.body, 6, 8);
      EXPECT_EQ(rd(m.body, 14, 8), t);  // publish_time = log_time
      if (last_time.count(ch)) {
        EXPECT_GE(t, last_time[ch]);
      }
      last_time[ch] = t;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    if (lo <= hi) {
      EXPECT_EQ(rd(r.body, 0, 8), lo);
      EXPECT_EQ(rd(r.body, 8, 8), hi);
    }
  }
  EXPECT_GT(chunk_count, 3);
  EXPECT_EQ(messages, 44);

  // Summary: grouped by opcode (schemas, channels, chunk indexes, statistics), then the summary offsets.
  const auto summary = records(f, summary_start, offsets_start);
  std::vector<int> ops;
  for (const Rec& r : summary)
    if (ops.empty() || ops.back() != r.op) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<int>{0x03, 0x04, 0x08, 0x0B}));
  int chunk_indexes = 0;
  for (const Rec& r : summary) {
    if (r.op == 0x0B) {
      EXPECT_EQ(rd(r.body, 0, 8), 44u);
      EXPECT_EQ(rd(r.body, 8, 2), 2u);
      EXPECT_EQ(rd(r.body, 10, 4), 3u);
      EXPECT_EQ(rd(r.body, 22, 4), static_cast<std::uint64_t>(chunk_count));
      EXPECT_EQ(rd(r.body, 26, 8), 0u);
      EXPECT_EQ(rd(r.body, 34, 8), 19000u);
      EXPECT_EQ(rd(r.body, 42, 4), 30u);  // three (u16, u64) entries
      EXPECT_EQ(rd(r.body, 46 + 10 * 2 + 2, 8), 4u);  // channel 3: k = 0, 5, 10, 15
    }
    if (r.op != 0x08) continue;
    ++chunk_indexes;
    const std::uint64_t at = rd(r.body, 16, 8), len = rd(r.body, 24, 8);
    ASSERT_TRUE(chunks.count(at)) << "chunk index points at no chunk";
    EXPECT_EQ(len, 9 + chunks[at]->body.size());
    EXPECT_EQ(rd(r.body, 0, 8), rd(chunks[at]->body, 0, 8));
    const std::uint64_t map_len = rd(r.body, 32, 4);
    std::uint64_t index_total = 0;
    for (std::size_t e = 0; e < map_len; e += 10) {
      const std::uint64_t ch = rd(r.body, 36 + e, 2), off = rd(r.body, 38 + e, 8);
      ASSERT_EQ(f[off], 0x07);
      EXPECT_EQ(rd(f, off + 9, 2), ch);
      index_total += 9 + rd(f, off + 1, 8);
      // Each entry points at a message of that channel and time inside the chunk's records.
      const std::string inner = chunks[at]->body.substr(40);
      const std::uint64_t n = rd(f, off + 11, 4);
      for (std::uint64_t k = 0; k < n; k += 16) {
        const std::uint64_t t = rd(f, off + 15 + k, 8), o = rd(f, off + 23 + k, 8);
        ASSERT_EQ(inner[o], 0x05);
        EXPECT_EQ(rd(inner, o + 9, 2), ch);
        EXPECT_EQ(rd(inner, o + 15, 8), t);
      }
    }
    EXPECT_EQ(rd(r.body, 36 + map_len, 8), index_total);
    EXPECT_EQ(at + len + index_total,  // the indexes fill the gap up to the next chunk or the Data End
              chunks.upper_bound(at) == chunks.end() ? data.back().at : chunks.upper_bound(at)->first);
  }
  EXPECT_EQ(chunk_indexes, chunk_count);
  // Summary offsets: one per group, covering it exactly.
  const auto offsets = records(f, offsets_start, footer_at);
  ASSERT_EQ(offsets.size(), 4u);
  std::uint64_t expect_at = summary_start;
  for (const Rec& o : offsets) {
    ASSERT_EQ(o.op, 0x0E);
    EXPECT_EQ(rd(o.body, 1, 8), expect_at);
    EXPECT_EQ(static_cast<unsigned char>(f[expect_at]), static_cast<unsigned char>(o.body[0]));
    expect_at += rd(o.body, 9, 8);
  }
  EXPECT_EQ(expect_at, offsets_start);
}

TEST(McapWriter, SameCallsSameBytes) {
  TempDir tmp;
  for (const char* name : {"a.mcap", "b.mcap"}) {
    mcap::Writer w(tmp.path() / name);
    w.add_channel(w.add_schema("A", "jsonschema", "{}"), "/a", "json");
    for (int k = 0; k < 100; ++k) w.write(1, 10u * k, "{\"x\":1}");
    w.close();
  }
  EXPECT_EQ(slurp(tmp.path() / "a.mcap"), slurp(tmp.path() / "b.mcap"));
}

TEST(McapWriter, EmptyFileIsStillComplete) {
  TempDir tmp;
  { mcap::Writer w(tmp.path() / "e.mcap"); }  // the destructor finishes it
  const std::string f = slurp(tmp.path() / "e.mcap");
  EXPECT_EQ(f.substr(f.size() - 8), std::string(mcap::kMagic));
  EXPECT_EQ(f[f.size() - 8 - 29], 0x02);
}

TEST(McapWriter, FailedWriteNamesTheFile) {
  mcap::Writer w("/dev/full");
  w.add_channel(w.add_schema("A", "jsonschema", "{}"), "/a", "json");
  w.write(1, 0, "{}");
  std::string e;
  try {
    w.close();
  } catch (const std::runtime_error& x) {
    e = x.what();
  }
  EXPECT_EQ(e, "cannot write '/dev/full': No space left on device");
}

TEST(McapWriter, UnknownIdsAreRefused) {
  TempDir tmp;
  mcap::Writer w(tmp.path() / "x.mcap");
  EXPECT_THROW(w.add_channel(1, "/a", "json"), std::invalid_argument);
  w.add_channel(0, "/a", "json");  // schema 0: none
  EXPECT_THROW(w.write(2, 0, "{}"), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0, "{}"), std::invalid_argument);
}

}  // namespace

namespace {

TEST(McapCrc, CombineEqualsTheCrcOfTheConcatenation) {
  std::mt19937 rng(11);
  std::string data(5000, '\0');
  for (char& c : data) c = static_cast<char>(rng() & 0xFF);
  for (std::size_t cut : {0u, 1u, 8u, 100u, 2049u, 4999u, 5000u}) {
    const std::string a = data.substr(0, cut), b = data.substr(cut);
    EXPECT_EQ(mcap::crc32_combine(mcap::crc32(a), mcap::crc32(b), b.size()), crc32_bitwise(data)) << cut;
  }
  EXPECT_EQ(mcap::crc32_combine(mcap::crc32("12345"), mcap::crc32("6789"), 4), 0xCBF43926u);
}

}  // namespace
