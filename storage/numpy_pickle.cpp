// The pickle virtual machine behind ParseNumpyPickle. Objects live in an arena and refer to each
// other by index, so memo references and self-referencing containers cannot leak or recurse, and
// nothing here recurses over the input's structure.
#include "storage/numpy_pickle.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "core/error.h"

namespace choreo::storage {
namespace {

// A motion pickle holds a few dozen objects; these bounds only stop hostile inputs.
constexpr std::size_t kMaxObjects = std::size_t{1} << 17;
constexpr std::size_t kMaxStack = std::size_t{1} << 17;
constexpr std::size_t kMaxContained = std::size_t{1} << 20;

enum class Kind {
  kNone,
  kBool,
  kInt,
  kFloat,
  kStr,
  kBytes,
  kTuple,
  kList,
  kDict,
  kGlobal,
  kDtype,
  kArray
};

const char* KindName(Kind kind) {
  switch (kind) {
    case Kind::kNone: return "None";
    case Kind::kBool: return "bool";
    case Kind::kInt: return "int";
    case Kind::kFloat: return "float";
    case Kind::kStr: return "str";
    case Kind::kBytes: return "bytes";
    case Kind::kTuple: return "tuple";
    case Kind::kList: return "list";
    case Kind::kDict: return "dict";
    case Kind::kGlobal: return "global";
    case Kind::kDtype: return "numpy.dtype";
    default: return "numpy.ndarray";
  }
}

// The callables numpy pickles refer to; nothing else may be called.
enum Callable : std::int64_t {
  kReconstruct,
  kNdarrayClass,
  kDtypeClass,
  kScalar,
  kFromBuffer,
  kCodecsEncode
};

using Id = std::uint32_t;

struct Object {
  Kind kind = Kind::kNone;
  std::int64_t integer = 0;  // kBool, kInt, kGlobal (a Callable)
  double real = 0.0;         // kFloat
  std::string text;          // kStr (UTF-8); kBytes made by _codecs.encode
  std::string_view bytes;    // kBytes: a view into the input or into `text`
  std::vector<Id> items;     // kTuple, kList; kDict as key, value, key, value...
  NumpyDtype dtype;          // kDtype
  bool built = false;        // kArray: filled in (by BUILD, _frombuffer or scalar)
  NumpyArray array;          // kArray
};

class Machine {
 public:
  Machine(std::string_view input, const std::string& name) : input_(input), name_(name) {}

  NumpyDict Run() {
    while (true) {
      Require(pos_ < input_.size(), ErrorKind::kFormat,
              [&] { return name_ + ": pickle ends before its STOP opcode (truncated file?)"; });
      op_pos_ = pos_;
      const auto op = static_cast<unsigned char>(input_[pos_++]);
      if (op == '.') break;
      Step(op);
    }
    Require(!stack_.empty(), ErrorKind::kFormat, name_ + ": pickle is empty");
    return Result(stack_.back());
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(ErrorKind::kFormat, name_ + ": not a supported numpy pickle: " + what +
                                        " (at byte " + std::to_string(op_pos_) + ")");
  }
  void Check(bool condition, const std::string& what) const {
    if (!condition) Fail(what);
  }

  // ---- reading the opcode stream ----
  std::string_view Take(std::uint64_t n) {
    if (n > input_.size() - pos_) {
      Fail("declares " + std::to_string(n) + " bytes but only " +
           std::to_string(input_.size() - pos_) + " remain (truncated or corrupt file)");
    }
    const std::string_view view = input_.substr(pos_, n);
    pos_ += n;
    return view;
  }
  std::uint64_t Unsigned(int size) {
    const std::string_view b = Take(size);
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= std::uint64_t{static_cast<unsigned char>(b[i])} << (8 * i);
    return v;
  }
  std::string_view Line() {
    const std::size_t end = input_.find('\n', pos_);
    Check(end != std::string_view::npos, "unterminated text argument");
    const std::string_view line = input_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return line;
  }

  // ---- objects, stack, memo ----
  Id New(Kind kind) {
    Check(objects_.size() < kMaxObjects,
          "more than " + std::to_string(kMaxObjects) + " objects: too large to be a motion pickle");
    objects_.push_back(std::make_unique<Object>());
    objects_.back()->kind = kind;
    return static_cast<Id>(objects_.size() - 1);
  }
  Object& At(Id id) { return *objects_[id]; }
  // Containers can grow by references to memoised objects without new objects: bound that too.
  void Grow(std::size_t items) {
    contained_ += items;
    Check(contained_ <= kMaxContained,
          "containers hold more than " + std::to_string(kMaxContained) + " items");
  }
  void Push(Id id) {
    Check(stack_.size() < kMaxStack, "stack deeper than " + std::to_string(kMaxStack));
    stack_.push_back(id);
  }
  Id Pop() {
    Check(stack_.size() > StackFloor(), "stack underflow");
    const Id id = stack_.back();
    stack_.pop_back();
    return id;
  }
  Object& Top() {
    Check(stack_.size() > StackFloor(), "stack underflow");
    return At(stack_.back());
  }
  std::size_t StackFloor() const { return marks_.empty() ? 0 : marks_.back(); }
  std::vector<Id> PopMark() {
    Check(!marks_.empty(), "no MARK on the stack");
    const std::size_t mark = marks_.back();
    marks_.pop_back();
    std::vector<Id> items(stack_.begin() + static_cast<std::ptrdiff_t>(mark), stack_.end());
    stack_.resize(mark);
    return items;
  }
  void Memo(std::uint64_t index) {
    Check(!stack_.empty(), "memoize with an empty stack");
    Check(memo_.size() < kMaxObjects || memo_.count(index), "memo too large");
    memo_[index] = stack_.back();
  }
  void Recall(std::uint64_t index) {
    const auto it = memo_.find(index);
    Check(it != memo_.end(), "memo entry " + std::to_string(index) + " was never stored");
    Push(it->second);
  }

  Id MakeInt(std::int64_t v, Kind kind = Kind::kInt) {
    const Id id = New(kind);
    At(id).integer = v;
    return id;
  }
  Id MakeBytes(std::string_view view) {
    const Id id = New(Kind::kBytes);
    At(id).bytes = view;
    return id;
  }
  Id MakeStr(std::string_view text) {
    const Id id = New(Kind::kStr);
    At(id).text = std::string(text);
    return id;
  }
  Id MakeTuple(std::vector<Id> items) {
    const Id id = New(Kind::kTuple);
    At(id).items = std::move(items);
    return id;
  }

  void Step(unsigned char op) {
    switch (op) {
      case 0x80: {  // PROTO
        const auto protocol = Unsigned(1);
        Check(protocol >= 2 && protocol <= 5,
              "pickle protocol " + std::to_string(protocol) + " (2 to 5 are supported)");
        break;
      }
      case 0x95: Unsigned(8); break;  // FRAME: a size hint only
      case '(':
        Check(marks_.size() < kMaxStack, "more than " + std::to_string(kMaxStack) + " open MARKs");
        marks_.push_back(stack_.size());
        break;
      case '0': Pop(); break;
      case '1': PopMark(); break;
      case '2': Top(), Push(stack_.back()); break;
      case 'N': Push(New(Kind::kNone)); break;
      case 0x88: Push(MakeInt(1, Kind::kBool)); break;
      case 0x89: Push(MakeInt(0, Kind::kBool)); break;
      case 'K': Push(MakeInt(static_cast<std::int64_t>(Unsigned(1)))); break;
      case 'M': Push(MakeInt(static_cast<std::int64_t>(Unsigned(2)))); break;
      case 'J':
        Push(MakeInt(static_cast<std::int32_t>(static_cast<std::uint32_t>(Unsigned(4)))));
        break;
      case 0x8a: {  // LONG1: little-endian two's complement of n bytes
        const auto n = static_cast<int>(Unsigned(1));
        Check(n <= 8, "integer of " + std::to_string(n) + " bytes is too large");
        std::uint64_t v = n ? Unsigned(n) : 0;
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~std::uint64_t{0} << (8 * n);
        Push(MakeInt(static_cast<std::int64_t>(v)));
        break;
      }
      case 'G': {  // BINFLOAT: big-endian double
        const std::string_view b = Take(8);
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | static_cast<unsigned char>(b[i]);
        const Id id = New(Kind::kFloat);
        std::memcpy(&At(id).real, &bits, 8);
        Push(id);
        break;
      }
      case 0x8c: Push(MakeStr(Take(Unsigned(1)))); break;    // SHORT_BINUNICODE
      case 'X': Push(MakeStr(Take(Unsigned(4)))); break;     // BINUNICODE
      case 0x8d: Push(MakeStr(Take(Unsigned(8)))); break;    // BINUNICODE8
      case 'C':                                              // SHORT_BINBYTES
      case 'U': Push(MakeBytes(Take(Unsigned(1)))); break;   // SHORT_BINSTRING (Python 2 str)
      case 'B':                                              // BINBYTES
      case 'T': Push(MakeBytes(Take(Unsigned(4)))); break;   // BINSTRING
      case 0x8e:                                             // BINBYTES8
      case 0x96: Push(MakeBytes(Take(Unsigned(8)))); break;  // BYTEARRAY8
      case '}': Push(New(Kind::kDict)); break;
      case ']': Push(New(Kind::kList)); break;
      case ')': Push(MakeTuple({})); break;
      case 't': Push(MakeTuple(PopMark())); break;
      case 0x85: Push(MakeTuple({Pop()})); break;
      case 0x86: {
        const Id b = Pop(), a = Pop();
        Push(MakeTuple({a, b}));
        break;
      }
      case 0x87: {
        const Id c = Pop(), b = Pop(), a = Pop();
        Push(MakeTuple({a, b, c}));
        break;
      }
      case 'l': {
        std::vector<Id> items = PopMark();
        const Id id = New(Kind::kList);
        At(id).items = std::move(items);
        Push(id);
        break;
      }
      case 'd': {
        std::vector<Id> items = PopMark();
        Check(items.size() % 2 == 0, "DICT with an odd number of items");
        const Id id = New(Kind::kDict);
        At(id).items = std::move(items);
        Push(id);
        break;
      }
      case 'a': {
        const Id value = Pop();
        Object& list = Top();
        Check(list.kind == Kind::kList, std::string("APPEND to a ") + KindName(list.kind));
        Grow(1);
        list.items.push_back(value);
        break;
      }
      case 'e': {
        std::vector<Id> values = PopMark();
        Object& list = Top();
        Check(list.kind == Kind::kList, std::string("APPENDS to a ") + KindName(list.kind));
        Grow(values.size());
        list.items.insert(list.items.end(), values.begin(), values.end());
        break;
      }
      case 's': {
        const Id value = Pop(), key = Pop();
        Object& dict = Top();
        Check(dict.kind == Kind::kDict, std::string("SETITEM on a ") + KindName(dict.kind));
        Grow(2);
        dict.items.push_back(key), dict.items.push_back(value);
        break;
      }
      case 'u': {
        std::vector<Id> items = PopMark();
        Check(items.size() % 2 == 0, "SETITEMS with an odd number of items");
        Object& dict = Top();
        Check(dict.kind == Kind::kDict, std::string("SETITEMS on a ") + KindName(dict.kind));
        Grow(items.size());
        dict.items.insert(dict.items.end(), items.begin(), items.end());
        break;
      }
      case 'q': Memo(Unsigned(1)); break;    // BINPUT
      case 'r': Memo(Unsigned(4)); break;    // LONG_BINPUT
      case 0x94: Memo(memo_.size()); break;  // MEMOIZE
      case 'h': Recall(Unsigned(1)); break;  // BINGET
      case 'j': Recall(Unsigned(4)); break;  // LONG_BINGET
      case 'c': {                            // GLOBAL "module\nname\n"
        const std::string_view module = Line();
        const std::string_view name = Line();
        Push(Global(module, name));
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        const Id name = Pop(), module = Pop();
        Check(At(name).kind == Kind::kStr && At(module).kind == Kind::kStr,
              "STACK_GLOBAL needs two strings");
        Push(Global(At(module).text, At(name).text));
        break;
      }
      case 'R': {
        const Id args = Pop(), callable = Pop();
        Push(Reduce(callable, args));
        break;
      }
      case 'b': {
        const Id state = Pop();
        Top();
        Build(stack_.back(), state);
        break;
      }
      case 0x97:
      case 0x98: Fail("out-of-band buffers (pickle protocol 5 with buffer_callback)");
      default: {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", op);
        Fail(std::string("unsupported opcode ") + hex +
             (op >= 0x20 && op < 0x7f ? std::string(" '") + char(op) + "'" : std::string()));
      }
    }
  }

  Id Global(std::string_view module, std::string_view name) {
    const bool multiarray = module == "numpy.core.multiarray" || module == "numpy._core.multiarray";
    const bool numeric = module == "numpy.core.numeric" || module == "numpy._core.numeric";
    std::int64_t callable;
    if (multiarray && name == "_reconstruct") {
      callable = kReconstruct;
    } else if (multiarray && name == "scalar") {
      callable = kScalar;
    } else if (numeric && name == "_frombuffer") {
      callable = kFromBuffer;
    } else if (module == "numpy" && name == "ndarray") {
      callable = kNdarrayClass;
    } else if (module == "numpy" && name == "dtype") {
      callable = kDtypeClass;
    } else if (module == "_codecs" && name == "encode") {
      callable = kCodecsEncode;
    } else {
      Fail("refers to " + std::string(module) + "." + std::string(name) +
           " (only numpy arrays and numbers are allowed)");
    }
    return MakeInt(callable, Kind::kGlobal);
  }

  const Object& Arg(const Object& args, std::size_t i, Kind kind, const char* what) {
    Check(i < args.items.size(), std::string("missing argument ") + what);
    const Object& arg = At(args.items[i]);
    Check(arg.kind == kind,
          std::string(what) + " is a " + KindName(arg.kind) + ", expected " + KindName(kind));
    return arg;
  }

  std::vector<std::int64_t> Shape(const Object& tuple) {
    Check(tuple.kind == Kind::kTuple, "array shape is not a tuple");
    Check(tuple.items.size() <= 32, "array of more than 32 dimensions");
    std::vector<std::int64_t> shape;
    for (Id id : tuple.items) {
      const Object& dim = At(id);
      Check(dim.kind == Kind::kInt && dim.integer >= 0, "array dimension is not a size");
      shape.push_back(dim.integer);
    }
    return shape;
  }

  Id Reduce(Id callable_id, Id args_id) {
    const Object& callable = At(callable_id);
    Check(callable.kind == Kind::kGlobal, std::string("REDUCE calls a ") + KindName(callable.kind));
    const Object& args = At(args_id);
    Check(args.kind == Kind::kTuple, "REDUCE arguments are not a tuple");
    switch (callable.integer) {
      case kReconstruct: {  // _reconstruct(ndarray, shape, typecode): an empty array to BUILD
        Arg(args, 0, Kind::kGlobal, "_reconstruct class");
        Check(At(args.items[0]).integer == kNdarrayClass, "_reconstruct of a non-ndarray class");
        return New(Kind::kArray);
      }
      case kDtypeClass: {  // dtype('f4', align, copy)
        const Object& descr = Arg(args, 0, Kind::kStr, "dtype name");
        const auto dtype = ParseNumpyDtype(descr.text);
        Check(dtype.has_value(), "unsupported dtype '" + descr.text +
                                     "' (numeric dtypes only: bool, int, uint, float)");
        const Id id = New(Kind::kDtype);
        At(id).dtype = *dtype;
        return id;
      }
      case kScalar: {  // scalar(dtype, bytes): a numpy number
        const NumpyDtype dtype = Arg(args, 0, Kind::kDtype, "scalar dtype").dtype;
        const std::string_view raw = Arg(args, 1, Kind::kBytes, "scalar data").bytes;
        const Id id = New(Kind::kArray);
        At(id).array = DecodeNumpyArray(dtype, {}, false, raw, name_ + ": numpy scalar");
        At(id).built = true;
        return id;
      }
      case kFromBuffer: {  // _frombuffer(buffer, dtype, shape, order)
        const std::string_view raw = Arg(args, 0, Kind::kBytes, "array buffer").bytes;
        const NumpyDtype dtype = Arg(args, 1, Kind::kDtype, "array dtype").dtype;
        Check(args.items.size() >= 3, "missing array shape");
        const std::vector<std::int64_t> shape = Shape(At(args.items[2]));
        const std::string& order = Arg(args, 3, Kind::kStr, "array order").text;
        Check(order == "C" || order == "F", "array order '" + order + "'");
        const Id id = New(Kind::kArray);
        At(id).array = DecodeNumpyArray(dtype, shape, order == "F", raw, name_);
        At(id).built = true;
        return id;
      }
      case kCodecsEncode: {  // encode(str, 'latin1'): how protocol 2 spells bytes
        const std::string& text = Arg(args, 0, Kind::kStr, "encoded text").text;
        const std::string& codec = Arg(args, 1, Kind::kStr, "codec").text;
        Check(codec == "latin1" || codec == "latin-1" || codec == "iso-8859-1",
              "codec '" + codec + "'");
        const Id id = New(Kind::kBytes);
        At(id).text = Latin1FromUtf8(text);
        At(id).bytes = At(id).text;
        return id;
      }
      default: Fail("calls numpy.ndarray directly");
    }
  }

  std::string Latin1FromUtf8(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c < 0x80) {
        out += static_cast<char>(c);
      } else {
        Check((c == 0xc2 || c == 0xc3) && i + 1 < text.size() &&
                  (static_cast<unsigned char>(text[i + 1]) & 0xc0) == 0x80,
              "latin1-encoded text holds a character above U+00FF or invalid UTF-8");
        out +=
            static_cast<char>(((c & 0x03) << 6) | (static_cast<unsigned char>(text[++i]) & 0x3f));
      }
    }
    return out;
  }

  void Build(Id target_id, Id state_id) {
    Object& target = At(target_id);
    const Object& state = At(state_id);
    if (target.kind == Kind::kDtype) {  // (version, byte order, subarray, names, fields, ...)
      Check(state.kind == Kind::kTuple && state.items.size() >= 2, "dtype state is not a tuple");
      const Object& order = Arg(state, 1, Kind::kStr, "dtype byte order");
      Check(order.text == "<" || order.text == ">" || order.text == "|" || order.text == "=",
            "dtype byte order '" + order.text + "'");
      for (std::size_t i = 2; i < std::min<std::size_t>(state.items.size(), 5); ++i) {
        Check(At(state.items[i]).kind == Kind::kNone, "structured or sub-array dtype");
      }
      if (target.dtype.item_size > 1) target.dtype.big_endian = order.text == ">";
      return;
    }
    Check(target.kind == Kind::kArray, std::string("BUILD on a ") + KindName(target.kind));
    Check(!target.built, "array built twice");
    // (version, shape, dtype, is_fortran, data), or the same without the version.
    Check(state.kind == Kind::kTuple && (state.items.size() == 4 || state.items.size() == 5),
          "array state is not a 4- or 5-tuple");
    const std::size_t first = state.items.size() - 4;
    const std::vector<std::int64_t> shape = Shape(At(state.items[first]));
    const NumpyDtype dtype = Arg(state, first + 1, Kind::kDtype, "array dtype").dtype;
    const Object& fortran = At(state.items[first + 2]);
    Check(fortran.kind == Kind::kBool || fortran.kind == Kind::kInt, "array order flag");
    const Object& data = At(state.items[first + 3]);
    Check(data.kind == Kind::kBytes, std::string("array data is a ") + KindName(data.kind) +
                                         " (object arrays are not supported)");
    target.array = DecodeNumpyArray(dtype, shape, fortran.integer != 0, data.bytes, name_);
    target.built = true;
  }

  NumpyDict Result(Id top) {
    const Object& dict = At(top);
    Check(dict.kind == Kind::kDict,
          std::string("the pickled object is a ") + KindName(dict.kind) + ", not a dict");
    NumpyDict result;
    for (std::size_t i = 0; i + 1 < dict.items.size(); i += 2) {
      const Object& key = At(dict.items[i]);
      Object& value = At(dict.items[i + 1]);
      Check(key.kind == Kind::kStr, std::string("dict key is a ") + KindName(key.kind));
      result.arrays.erase(key.text);
      NumpyArray number;
      switch (value.kind) {
        case Kind::kArray:
          Check(value.built, "array '" + key.text + "' was never filled in");
          result.arrays[key.text] = value.array;
          break;
        case Kind::kFloat:
        case Kind::kInt:
        case Kind::kBool:
          number.dtype = value.kind == Kind::kFloat ? NumpyDtype{'f', 8, false}
                         : value.kind == Kind::kInt ? NumpyDtype{'i', 8, false}
                                                    : NumpyDtype{'b', 1, false};
          number.values = {value.kind == Kind::kFloat ? value.real
                                                      : static_cast<double>(value.integer)};
          result.arrays[key.text] = std::move(number);
          break;
        default: result.other_keys.push_back(key.text);
      }
    }
    return result;
  }

  std::string_view input_;
  const std::string& name_;
  std::size_t pos_ = 0;
  std::size_t op_pos_ = 0;
  std::vector<std::unique_ptr<Object>> objects_;
  std::vector<Id> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, Id> memo_;
  std::size_t contained_ = 0;  // items appended to lists and dicts so far
};

}  // namespace

NumpyDict ParseNumpyPickle(std::string_view bytes, const std::string& name_for_errors) {
  return Machine(bytes, name_for_errors).Run();
}

}  // namespace choreo::storage
