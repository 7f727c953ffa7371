#include "drivers/starcam/starcam_source.hpp"

#include "daemon/common/mono_clock.hpp"

namespace pointing::drivers::starcam {
namespace {

StreamLinkConfig link_config(const StarcamLinkConfig& c) {
  StreamLinkConfig l;
  l.transport = c.transport;
  l.device = c.device;
  l.baud = c.baud;
  l.silence_timeout_ns = s_to_ns(c.silence_timeout_s);
  l.retry_first_ns = s_to_ns(c.retry_first_s);
  l.retry_max_ns = s_to_ns(c.retry_max_s);
  return l;
}

}  // namespace

StarcamSource::StarcamSource(boost::asio::io_context& io, const StarcamLinkConfig& config,
                             StarcamCallback on_report)
    : on_report_(std::move(on_report)),
      link_(io, link_config(config),
            [this](std::string_view bytes, std::int64_t t_ns) { parser_.feed(bytes, t_ns, on_report_); }) {}

StarcamLinkStatus StarcamSource::status() const {
  StarcamLinkStatus s;
  static_cast<StreamLinkCounters&>(s) = link_.counters();
  s.parser = parser_.counters();
  return s;
}

}  // namespace pointing::drivers::starcam
