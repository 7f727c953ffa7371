// Requirements I2C-1..I2C-3 (drivers/i2c/README.md): errno mapping, the Linux i2c-dev transport's
// start-up errors, the socket frame codec.
#include <gtest/gtest.h>

#include <cerrno>
#include <random>

#include "drivers/i2c/errno_map.hpp"
#include "drivers/i2c/linux_i2c_dev.hpp"
#include "drivers/i2c/socket_protocol.hpp"

namespace pointing::drivers::i2c {
namespace {

TEST(ErrnoMap, PiNackAndKernelFaultCodesMapToClasses) {  // I2C-2
  EXPECT_EQ(classify_errno(EREMOTEIO), I2cError::nack);  // i2c-bcm2835 NACK
  EXPECT_EQ(classify_errno(ENXIO), I2cError::nack);      // fault-codes.rst address NACK
  EXPECT_EQ(classify_errno(ETIMEDOUT), I2cError::timeout);
  EXPECT_EQ(classify_errno(EAGAIN), I2cError::arbitration_lost);
  EXPECT_EQ(classify_errno(EBUSY), I2cError::bus_error);
  EXPECT_EQ(classify_errno(ESHUTDOWN), I2cError::bus_error);
  EXPECT_EQ(classify_errno(EIO), I2cError::io_error);
  EXPECT_EQ(classify_errno(EOPNOTSUPP), I2cError::not_supported);
  EXPECT_EQ(classify_errno(EPROTO), I2cError::protocol);
  EXPECT_EQ(classify_errno(EBADMSG), I2cError::protocol);
  EXPECT_EQ(classify_errno(EINVAL), I2cError::bad_length);
  EXPECT_EQ(classify_errno(ENODEV), I2cError::no_device);
  EXPECT_EQ(classify_errno(ENOENT), I2cError::no_device);
  EXPECT_EQ(classify_errno(12345), I2cError::io_error);
  EXPECT_EQ(classify_errno(0), I2cError::none);
  EXPECT_TRUE(is_transient(I2cError::nack));
  EXPECT_TRUE(is_transient(I2cError::timeout));
  EXPECT_FALSE(is_transient(I2cError::bad_length));
  EXPECT_FALSE(is_transient(I2cError::not_supported));
  EXPECT_STREQ(to_string(I2cError::nack), "NACK");
}

TEST(ErrnoMap, RetriesAreBoundedAndOnlyForTransientClasses) {  // I2C-2
  int calls = 0;
  auto always = [&](I2cError e) {
    return [&calls, e] {
      ++calls;
      return i2c_fail(e, 0);
    };
  };
  EXPECT_EQ(with_retries(2, always(I2cError::nack)).error().error, I2cError::nack);
  EXPECT_EQ(calls, 3);  // first try + 2 retries
  calls = 0;
  EXPECT_FALSE(with_retries(2, always(I2cError::bad_length)).has_value());
  EXPECT_EQ(calls, 1);  // not transient: no retry
  calls = 0;
  const auto second_ok = with_retries(3, [&]() -> I2cStatus {
    if (++calls == 1) return i2c_fail(I2cError::timeout, ETIMEDOUT);
    return {};
  });
  EXPECT_TRUE(second_ok.has_value());
  EXPECT_EQ(calls, 2);
}

TEST(LinuxI2cDev, MissingAdapterIsAClearStartUpError) {  // I2C-2, I2C-16
  const auto r = LinuxI2cDev::open("/dev/i2c-97");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().error, I2cError::no_device);
  EXPECT_EQ(r.error().sys_errno, ENOENT);
  EXPECT_NE(r.error().message.find("/dev/i2c-97"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("i2c-dev"), std::string::npos) << r.error().message;
}

TEST(LinuxI2cDev, NonAdapterNodeIsRefusedAtOpen) {  // I2C-2: I2C_FUNCS check
  const auto r = LinuxI2cDev::open("/dev/null");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("is not an I2C adapter"), std::string::npos) << r.error().message;
}

TEST(SocketProtocol, RequestAndResponseRoundTrip) {  // I2C-3
  std::vector<std::uint8_t> buf;
  const std::uint8_t tx[2] = {0x3B, 0x99};
  wire::encode_request(0x68, 0xBEEF, tx, 14, buf);
  ASSERT_EQ(buf.size(), wire::kRequestHeaderBytes + 2);
  EXPECT_EQ(buf[0], 'I');
  EXPECT_EQ(buf[5], 0xEF);  // little-endian seq
  wire::Request req;
  std::size_t used = 0;
  for (std::size_t n = 0; n < buf.size(); ++n) {  // every prefix is "need more"
    EXPECT_EQ(wire::parse_request(std::span(buf).first(n), req, used), wire::Parse::need_more) << n;
  }
  ASSERT_EQ(wire::parse_request(buf, req, used), wire::Parse::ok);
  EXPECT_EQ(used, buf.size());
  EXPECT_EQ(req.addr7, 0x68);
  EXPECT_EQ(req.seq, 0xBEEF);
  EXPECT_EQ(req.rx_len, 14);
  EXPECT_EQ(req.tx, (std::vector<std::uint8_t>{0x3B, 0x99}));

  wire::Response resp{7, I2cError::nack, EREMOTEIO, {}};
  buf.clear();
  wire::encode_response(resp, buf);
  wire::Response back;
  ASSERT_EQ(wire::parse_response(buf, back, used), wire::Parse::ok);
  EXPECT_EQ(back.seq, 7);
  EXPECT_EQ(back.status, I2cError::nack);
  EXPECT_EQ(back.sys_errno, EREMOTEIO);
}

TEST(SocketProtocol, GarbageAndOversizeAreRejected) {  // I2C-3
  wire::Request req;
  std::size_t used = 0;
  const std::vector<std::uint8_t> junk = {'G', 'E', 'T', ' '};
  EXPECT_EQ(wire::parse_request(junk, req, used), wire::Parse::bad);
  std::vector<std::uint8_t> big;
  wire::encode_request(0x68, 1, {}, 0, big);
  big[9] = 0xFF;  // rx_len = 0xFF.. > 256
  big[10] = 0xFF;
  EXPECT_EQ(wire::parse_request(big, req, used), wire::Parse::bad);
  std::vector<std::uint8_t> bad_addr;
  wire::encode_request(0x68, 1, {}, 0, bad_addr);
  bad_addr[4] = 0x80;
  EXPECT_EQ(wire::parse_request(bad_addr, req, used), wire::Parse::bad);
  wire::Response resp;
  const std::vector<std::uint8_t> rjunk = {'i', '2', 1, 200};  // unknown status class
  EXPECT_EQ(wire::parse_response(rjunk, resp, used), wire::Parse::need_more);
  std::vector<std::uint8_t> r2(wire::kResponseHeaderBytes, 0);
  r2[0] = 'i';
  r2[1] = '2';
  r2[2] = 1;
  r2[3] = 200;
  EXPECT_EQ(wire::parse_response(r2, resp, used), wire::Parse::bad);
}

TEST(SocketProtocol, ArbitraryBytesNeverOverrunOrCrash) {  // I2C-3
  std::mt19937 rng(4);                                     // fixed seed: reproducible
  wire::Request req;
  wire::Response resp;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> buf(rng() % 300);
    for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
    if (i % 2 == 0 && buf.size() >= 4) {  // half the cases start with a valid prefix
      buf[0] = 'I';
      buf[1] = '2';
      buf[2] = 1;
      buf[3] = 1;
    }
    std::size_t used = 0;
    if (wire::parse_request(buf, req, used) == wire::Parse::ok) {
      ASSERT_LE(used, buf.size());
      ASSERT_EQ(used, wire::kRequestHeaderBytes + req.tx.size());
      ASSERT_LE(req.rx_len, wire::kMaxPayloadBytes);
    }
    if (wire::parse_response(buf, resp, used) == wire::Parse::ok) {
      ASSERT_LE(used, buf.size());
      ASSERT_EQ(used, wire::kResponseHeaderBytes + resp.rx.size());
    }
  }
}

}  // namespace
}  // namespace pointing::drivers::i2c
