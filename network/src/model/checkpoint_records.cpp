#include "tstn/network/model/internal/checkpoint_records.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/core/internal/zip_directory.h"

namespace tstn::network::internal {
namespace {

using geometry::internal::ascii_lower;
using geometry::internal::printable;

constexpr int kMaxDepth = 100;
constexpr const char* kDamaged = "the file is damaged or was not written by tstn; train again or restore it";

// A value on the pickle machine's stack. Only what the checks need is kept: integers, text, globals,
// tuples and storages; lists, dicts and objects are opaque. Values are shared, so that a memo entry
// fetched many times costs nothing.
struct Node {
  enum class Kind { kOpaque, kInt, kText, kGlobal, kTuple, kStorage };
  Kind kind = Kind::kOpaque;
  std::int64_t integer = 0;        // kInt; kStorage: the declared element count
  std::string text;                // kText, kGlobal ("module.name"), kStorage (its record)
  std::vector<std::shared_ptr<const Node>> items;  // kTuple
  std::int64_t itemsize = 0;       // kStorage
  int depth = 0;                   // of tuples within tuples
};
using Value = std::shared_ptr<const Node>;

Value opaque() {
  static const Value v = std::make_shared<Node>();
  return v;
}
Value make(Node::Kind kind, std::int64_t integer = 0, std::string text = {}) {
  auto n = std::make_shared<Node>();
  n->kind = kind;
  n->integer = integer;
  n->text = std::move(text);
  return n;
}

// Bytes of one element of torch.<Name>Storage; 0 for a name libtorch does not know.
std::int64_t storage_itemsize(const std::string& global) {
  static const std::map<std::string, std::int64_t> sizes = {
      {"torch.FloatStorage", 4},  {"torch.DoubleStorage", 8},   {"torch.HalfStorage", 2},
      {"torch.BFloat16Storage", 2}, {"torch.LongStorage", 8},   {"torch.IntStorage", 4},
      {"torch.ShortStorage", 2},  {"torch.CharStorage", 1},     {"torch.ByteStorage", 1},
      {"torch.BoolStorage", 1},   {"torch.ComplexFloatStorage", 8}, {"torch.ComplexDoubleStorage", 16}};
  const auto it = sizes.find(global);
  return it == sizes.end() ? 0 : it->second;
}

class PickleScan {
 public:
  PickleScan(std::string_view pickle, std::string record, std::string folder,
             const std::map<std::string, std::uint64_t>& sizes, const std::string& file, CheckpointRecordsReport& report)
      : p_(pickle), record_(std::move(record)), folder_(std::move(folder)), sizes_(sizes), file_(file), report_(report) {}

  void run() {
    while (true) {
      if (at_ >= p_.size()) fail("ends without its STOP opcode");
      const auto op = static_cast<unsigned char>(p_[at_]);
      op_at_ = at_++;
      if (op == '.') {  // STOP
        if (stack_.size() != 1 || !marks_.empty()) fail("stops with " + std::to_string(stack_.size()) + " values on its stack");
        return;
      }
      step(op);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError("the checkpoint's pickle " + record_ + " " + what + " (at byte " + std::to_string(op_at_) + ")",
                     {file_}, kDamaged);
  }

  // The next n bytes, inside the pickle.
  std::string_view take(std::size_t n) {
    if (p_.size() - at_ < n) fail("is cut short");
    const std::string_view s = p_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::uint64_t uint_le(std::size_t n) {
    const std::string_view s = take(n);
    std::uint64_t v = 0;
    for (std::size_t k = n; k-- > 0;) v = (v << 8) | static_cast<unsigned char>(s[k]);
    return v;
  }
  std::string_view line() {
    const std::size_t end = p_.find('\n', at_);
    if (end == std::string_view::npos) fail("has a GLOBAL without its end of line");
    const std::string_view s = p_.substr(at_, end - at_);
    at_ = end + 1;
    return s;
  }

  void push(Value v) { stack_.push_back(std::move(v)); }
  Value pop() {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("pops an empty stack");
    Value v = std::move(stack_.back());
    stack_.pop_back();
    return v;
  }
  const Value& top() const {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("reads an empty stack");
    return stack_.back();
  }
  // The values above the last mark, which is removed.
  std::vector<Value> pop_to_mark() {
    if (marks_.empty()) fail("has no MARK for a TUPLE, LIST, DICT, APPENDS or SETITEMS");
    const std::size_t m = marks_.back();
    marks_.pop_back();
    std::vector<Value> items(stack_.begin() + static_cast<std::ptrdiff_t>(m), stack_.end());
    stack_.resize(m);
    return items;
  }
  void push_tuple(std::vector<Value> items) {
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kTuple;
    for (const auto& item : items) n->depth = std::max(n->depth, item->depth + 1);
    // Nesting is bounded so that freeing a tuple cannot recurse deep enough to overflow the stack.
    if (n->depth > kMaxDepth) fail("nests tuples deeper than " + std::to_string(kMaxDepth));
    n->items = std::move(items);
    push(std::move(n));
  }
  // libtorch's unpickler reserves room for twice a new key's memo entries: a LONG_BINPUT of a key
  // near 2^31 had it ask for 4 GiB (found by fuzz_checkpoint). Pickles number their entries from 0
  // up, so a key past the entries stored so far is refused.
  void put(std::uint64_t key) {
    if (key > memo_.size()) {
      fail("stores memo entry " + std::to_string(key) + " after only " + std::to_string(memo_.size()) + " entries");
    }
    memo_[key] = top();
  }
  void get(std::uint64_t key) {
    const auto it = memo_.find(key);
    if (it == memo_.end()) fail("fetches memo entry " + std::to_string(key) + ", which was never stored");
    push(it->second);
  }

  void step(unsigned char op) {
    switch (op) {
      case 0x80: take(1); break;  // PROTO
      case '(': marks_.push_back(stack_.size()); break;  // MARK
      case '0': pop(); break;  // POP
      case '1': pop_to_mark(); break;  // POP_MARK
      case '2': push(top()); break;  // DUP
      case 'N': case 0x88: case 0x89: push(opaque()); break;  // NONE, NEWTRUE, NEWFALSE
      case 'K': push(make(Node::Kind::kInt, static_cast<std::int64_t>(uint_le(1)))); break;  // BININT1
      case 'M': push(make(Node::Kind::kInt, static_cast<std::int64_t>(uint_le(2)))); break;  // BININT2
      case 'J': {  // BININT: signed 32 bits
        const auto v = static_cast<std::uint32_t>(uint_le(4));
        std::int32_t s;
        std::memcpy(&s, &v, 4);
        push(make(Node::Kind::kInt, s));
        break;
      }
      case 0x8a: {  // LONG1: a little-endian two's-complement integer of n bytes
        const std::size_t n = static_cast<std::size_t>(uint_le(1));
        if (n > 8) {
          take(n);
          push(opaque());  // too wide to be a size, stride or offset; used as one, it is refused
          break;
        }
        std::uint64_t v = n ? uint_le(n) : 0;
        if (n && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~std::uint64_t{0} << (8 * n);  // sign-extend
        std::int64_t s;
        std::memcpy(&s, &v, 8);
        push(make(Node::Kind::kInt, s));
        break;
      }
      case 'G': take(8); push(opaque()); break;  // BINFLOAT
      case 'X': push(make(Node::Kind::kText, 0, std::string(take(static_cast<std::size_t>(uint_le(4)))))); break;  // BINUNICODE
      case 0x8c: push(make(Node::Kind::kText, 0, std::string(take(static_cast<std::size_t>(uint_le(1)))))); break;  // SHORT_BINUNICODE
      case 'U': case 'C': take(static_cast<std::size_t>(uint_le(1))); push(opaque()); break;  // SHORT_BINSTRING, SHORT_BINBYTES
      case 'T': case 'B': take(static_cast<std::size_t>(uint_le(4))); push(opaque()); break;  // BINSTRING, BINBYTES
      case ')': push_tuple({}); break;  // EMPTY_TUPLE
      case 't': push_tuple(pop_to_mark()); break;  // TUPLE
      case 0x85: case 0x86: case 0x87: {  // TUPLE1, TUPLE2, TUPLE3
        std::vector<Value> items(static_cast<std::size_t>(op - 0x84));
        for (std::size_t k = items.size(); k-- > 0;) items[k] = pop();
        push_tuple(std::move(items));
        break;
      }
      case ']': case '}': push(opaque()); break;  // EMPTY_LIST, EMPTY_DICT
      case 'l': case 'd': pop_to_mark(); push(opaque()); break;  // LIST, DICT
      case 'a': pop(); top(); break;  // APPEND
      case 'e': case 'u': pop_to_mark(); top(); break;  // APPENDS, SETITEMS
      case 's': pop(); pop(); top(); break;  // SETITEM
      case 'q': put(uint_le(1)); break;  // BINPUT
      case 'r': put(uint_le(4)); break;  // LONG_BINPUT
      case 'h': get(uint_le(1)); break;  // BINGET
      case 'j': get(uint_le(4)); break;  // LONG_BINGET
      case 'c': {  // GLOBAL
        const std::string module(line());
        push(make(Node::Kind::kGlobal, 0, module + "." + std::string(line())));
        break;
      }
      case 0x81: pop(); pop(); push(opaque()); break;  // NEWOBJ: class, args
      case 'b': pop(); top(); break;  // BUILD: the object stays
      case 'R': reduce(); break;
      case 'Q': persistent_load(); break;  // BINPERSID
      default: {
        static const char* hex = "0123456789abcdef";
        fail(std::string("holds opcode 0x") + hex[op >> 4] + hex[op & 15] + ", which libtorch's checkpoints never use");
      }
    }
  }

  // ('storage', torch.<Type>Storage, key, location, numel): the record data/<key> must hold numel
  // elements.
  void persistent_load() {
    const Value pid = pop();
    const auto& t = pid->items;
    if (pid->kind != Node::Kind::kTuple || t.size() != 5 || t[0]->kind != Node::Kind::kText || t[0]->text != "storage" ||
        t[1]->kind != Node::Kind::kGlobal || t[2]->kind != Node::Kind::kText || t[4]->kind != Node::Kind::kInt) {
      fail("holds a persistent reference that is not a ('storage', type, key, location, count) tuple");
    }
    const std::string& key = t[2]->text;
    if (key.empty() || key.size() > 20 || key.find_first_not_of("0123456789") != std::string::npos) {
      fail("names storage '" + printable(key) + "'; storages are numbered records");
    }
    const std::int64_t itemsize = storage_itemsize(t[1]->text);
    if (itemsize == 0) fail("holds storage type '" + printable(t[1]->text) + "'");
    const std::int64_t numel = t[4]->integer;
    const std::string name = folder_ + ascii_lower(key);  // as libtorch finds it, case ignored
    if (numel < 0 || numel > std::numeric_limits<std::int64_t>::max() / itemsize) {
      fail("declares " + std::to_string(numel) + " elements for storage " + name);
    }
    const auto it = sizes_.find(name);
    if (numel > 0 && it == sizes_.end()) fail("names storage record " + name + ", which the file lacks");
    const std::uint64_t have = it == sizes_.end() ? 0 : it->second;
    if (static_cast<std::uint64_t>(numel * itemsize) > have) {
      fail("declares " + std::to_string(numel) + " elements of " + std::to_string(itemsize) + " bytes for storage " +
           name + ", which holds " + std::to_string(have) + " bytes");
    }
    if (seen_.insert(name).second) ++report_.storages;
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kStorage;
    n->integer = numel;
    n->itemsize = itemsize;
    n->text = name;
    push(std::move(n));
  }

  void reduce() {
    const Value args = pop();
    const Value callable = pop();
    if (args->kind != Node::Kind::kTuple) fail("calls a function with arguments that are not a tuple");
    if (callable->kind == Node::Kind::kGlobal && callable->text.rfind("torch._utils.", 0) == 0) {
      if (callable->text != "torch._utils._rebuild_tensor_v2") {
        fail("rebuilds a tensor with " + printable(callable->text) + "; tstn writes only dense tensors");
      }
      check_tensor(args->items);
    }
    push(opaque());
  }

  // _rebuild_tensor_v2(storage, offset, sizes, strides, ...): every element the tensor can address,
  // offset + sum((size - 1) * stride), lies inside the storage.
  void check_tensor(const std::vector<Value>& a) {
    const int index = report_.tensors++;
    const std::string which = "tensor " + std::to_string(index);
    if (a.size() < 4 || a[0]->kind != Node::Kind::kStorage || a[1]->kind != Node::Kind::kInt ||
        a[2]->kind != Node::Kind::kTuple || a[3]->kind != Node::Kind::kTuple) {
      fail("rebuilds " + which + " from arguments that are not (storage, offset, sizes, strides)");
    }
    const auto& sizes = a[2]->items;
    const auto& strides = a[3]->items;
    if (sizes.size() != strides.size() || sizes.size() > 64) {
      fail("gives " + which + " " + std::to_string(sizes.size()) + " sizes and " + std::to_string(strides.size()) +
           " strides");
    }
    const std::int64_t offset = a[1]->integer;
    if (offset < 0) fail("gives " + which + " storage offset " + std::to_string(offset));
    std::int64_t last = offset;  // the furthest element addressed
    bool empty = false;
    for (std::size_t d = 0; d < sizes.size(); ++d) {
      if (sizes[d]->kind != Node::Kind::kInt || strides[d]->kind != Node::Kind::kInt || sizes[d]->integer < 0 ||
          strides[d]->integer < 0) {
        fail("gives " + which + " a size or stride that is not a non-negative integer in dimension " + std::to_string(d));
      }
      if (sizes[d]->integer == 0) empty = true;
      std::int64_t reach = 0;
      if (__builtin_mul_overflow(sizes[d]->integer == 0 ? 0 : sizes[d]->integer - 1, strides[d]->integer, &reach) ||
          __builtin_add_overflow(last, reach, &last)) {
        fail("gives " + which + " sizes and strides that address more elements than any file holds");
      }
    }
    const std::int64_t numel = a[0]->integer;
    if (!empty && last >= numel) {
      fail("gives " + which + " offset " + std::to_string(offset) + " and sizes and strides that reach element " +
           std::to_string(last) + " of storage " + a[0]->text + ", which holds " + std::to_string(numel));
    }
  }

  std::string_view p_;
  std::size_t at_ = 0, op_at_ = 0;
  std::string record_, folder_;
  const std::map<std::string, std::uint64_t>& sizes_;
  const std::string& file_;
  CheckpointRecordsReport& report_;
  std::vector<Value> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, Value> memo_;
  std::set<std::string> seen_;
};

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// [A-Za-z_][A-Za-z0-9_]*, and with dots between names when `dotted`.
bool is_name(std::string_view s, bool dotted = false) {
  if (s.empty()) return false;
  bool start = true;
  for (const char c : s) {
    if (dotted && c == '.' && !start) {
      start = true;
      continue;
    }
    if (!is_name_char(c) || (start && std::isdigit(static_cast<unsigned char>(c)))) return false;
    start = false;
  }
  return !start;
}

// A TorchScript type: names, dots, brackets, commas and spaces ("Tensor", "Optional[List[int]]",
// "__torch__.___torch_mangle_0.Module"); nothing that calls, assigns or quotes.
bool is_type(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return is_name_char(c) || c == '.' || c == '[' || c == ']' || c == ',' || c == ' '; });
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The text of a quoted key: anything printable but quotes and backslashes ("weight",
// "param_groups/size", "0x55a1d47ef1a0"), so that it cannot end the string.
bool is_key(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f && c != '"' && c != '\\'; });
}

// `["a", "b", ]` or `[]`, as libtorch writes the names of parameters, buffers and annotations.
bool is_name_list(std::string_view s) {
  if (!starts_with(s, "[") || s.back() != ']') return false;
  s = s.substr(1, s.size() - 2);
  while (!s.empty()) {
    if (!starts_with(s, "\"")) return false;
    const std::size_t close = s.find("\", ", 1);
    if (close == std::string_view::npos || !is_key(s.substr(1, close - 1))) return false;
    s.remove_prefix(close + 3);
  }
  return true;
}

bool is_declaration(std::string_view line) {
  if (line.find_first_not_of(' ') == std::string_view::npos) return true;
  if (starts_with(line, "class ")) {  // class NAME(BASE):
    const std::string_view rest = line.substr(6);
    const std::size_t open = rest.find('(');
    return open != std::string_view::npos && rest.size() > open + 3 && rest.substr(rest.size() - 2) == "):" &&
           is_name(rest.substr(0, open)) && is_name(rest.substr(open + 1, rest.size() - open - 3), true);
  }
  if (starts_with(line, "op_version_set = ")) {
    const std::string_view n = line.substr(17);
    return !n.empty() && std::all_of(n.begin(), n.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  }
  if (starts_with(line, "import ")) return is_name(line.substr(7), true);
  if (!starts_with(line, "  ") || line[2] == ' ') return false;
  const std::string_view body = line.substr(2);
  for (const std::string_view list : {std::string_view("__parameters__ = "), std::string_view("__buffers__ = "),
                                       std::string_view("__annotations__ = ")}) {
    if (starts_with(body, list)) return is_name_list(body.substr(list.size()));
  }
  if (starts_with(body, "__annotations__[\"")) {  // a name that is no identifier: __annotations__["0"] = Type
    const std::size_t close = body.find("\"] = ");
    return close != std::string_view::npos && close > 17 && is_key(body.substr(17, close - 17)) &&
           is_type(body.substr(close + 5));
  }
  const std::size_t colon = body.find(" : ");
  return colon != std::string_view::npos && is_name(body.substr(0, colon)) && is_type(body.substr(colon + 3));
}

}  // namespace

void check_checkpoint_code(std::string_view code, const std::string& record, const std::string& file) {
  long number = 1;
  for (std::size_t at = 0; at < code.size(); ++number) {
    const std::size_t end = std::min(code.find('\n', at), code.size());
    const std::string_view line = code.substr(at, end - at);
    if (!is_declaration(line)) {
      const bool method = line.find("def ") != std::string_view::npos;
      throw ModelError("line " + std::to_string(number) + " of the checkpoint's code record " + printable(record) +
                           (method ? " defines a method" : " is not an attribute declaration") + ": '" +
                           printable(line) + "'",
                       {file},
                       "tstn's checkpoints declare attributes only, and libtorch compiles a file's methods while "
                       "loading it; the file was not written by tstn, or was changed: train again or restore it");
    }
    at = end + 1;
  }
}

CheckpointRecordsReport check_checkpoint_records(const std::string& bytes, const std::string& file) {
  std::vector<geometry::internal::ZipEntry> entries;
  try {
    entries = geometry::internal::read_zip_directory(bytes, file, "a checkpoint is a libtorch zip archive");
  } catch (const InvalidInput& e) {
    throw ModelError("the checkpoint cannot be read: it is corrupt or not a tstn checkpoint (" + e.reason() + ")", {file},
                     "train again or point at the right file");
  }
  // libtorch finds records through miniz with case ignored (mz_zip_reader_locate_file, flags 0):
  // "archive/CODE/x.PY" is code it compiles and "archive/DATA.PKL" the pickle it reads. Names are
  // classified in lower case, and two that differ only in case are refused as a duplicate.
  for (auto& e : entries) e.name = ascii_lower(e.name);
  std::map<std::string, std::uint64_t> sizes;
  std::map<std::string, std::size_t> starts;
  auto ends_with = [](const std::string& name, const std::string& suffix) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  std::uint64_t inflated = 0;
  for (const auto& e : entries) {
    const std::string name = printable(e.name);
    // libtorch stores the pickles and the tensors' records as they are, and deflates only code. A
    // deflated record may not claim more than deflate can produce (about 1032:1), and all of them
    // together no more than any model's code: libtorch allocates what the directory declares.
    const bool stored = e.method == 0 && e.compressed == e.uncompressed;
    if (!stored) {
      if (ends_with(e.name, ".pkl") || e.name.find("/data/") != std::string::npos ||
          e.name.find("/constants/") != std::string::npos) {
        throw ModelError("the checkpoint's record " + name + " is compressed; libtorch stores pickles and tensors as they are",
                         {file}, kDamaged);
      }
      inflated += e.uncompressed;
      if (e.method != 8 || e.uncompressed > 1032 * e.compressed + 1024 || inflated > (std::uint64_t{64} << 20)) {
        throw ModelError("the checkpoint's record " + name + " declares " + std::to_string(e.uncompressed) +
                             " bytes from " + std::to_string(e.compressed) + " compressed, more than its code can be",
                         {file}, kDamaged);
      }
    }
    std::size_t start = 0;
    try {
      start = geometry::internal::zip_entry_data(bytes, e, "the checkpoint's record " + name, file);
    } catch (const InvalidInput& error) {
      throw ModelError(error.reason(), {file}, kDamaged);
    }
    if (!sizes.emplace(e.name, e.uncompressed).second) {
      throw ModelError("the checkpoint holds record " + name + " twice", {file}, kDamaged);
    }
    if (stored) starts[e.name] = start;
  }
  CheckpointRecordsReport report;
  for (const auto& e : entries) {
    // TorchScript code: archive/code/....py (the .debug_pkl beside each are pickles, read below).
    const std::size_t slash = e.name.find('/');
    if (slash == std::string::npos || !ends_with(e.name, ".py") || e.name.compare(slash, 6, "/code/") != 0) continue;
    if (starts.count(e.name)) {
      check_checkpoint_code(std::string_view(bytes).substr(starts.at(e.name), static_cast<std::size_t>(e.uncompressed)),
                            e.name, file);
      ++report.code_records;
    } else {
      report.deflated_code.push_back(e.name.substr(slash + 1));
    }
  }
  for (const auto& [name, size] : sizes) {
    // data.pkl and constants.pkl hold tensors, in records under data/ and constants/; the code's
    // .debug_pkl records are pickles too, without tensors, and are read as well when stored.
    if (!ends_with(name, "pkl") || starts.count(name) == 0) continue;
    const std::string folder = ends_with(name, ".pkl") ? name.substr(0, name.size() - 4) + "/" : name + "/";
    const std::string_view pickle = std::string_view(bytes).substr(starts.at(name), static_cast<std::size_t>(size));
    PickleScan(pickle, printable(name), folder, sizes, file, report).run();
    ++report.pickles;
  }
  if (report.pickles == 0) throw ModelError("the checkpoint holds no pickle (data.pkl)", {file}, kDamaged);
  return report;
}

}  // namespace tstn::network::internal
