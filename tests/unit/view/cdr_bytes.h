#pragma once
// A message as the bus carries it (CDR with its encapsulation), for the view's tests.

#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

namespace levyswarm::view::test {

template <class Msg>
std::string encode(const Msg& m) {
  std::vector<char> buf(1 << 16);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  return std::string(buf.data(), cdr.getSerializedDataLength());
}

}  // namespace levyswarm::view::test
