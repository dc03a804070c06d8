#include "tstn/network/model/flops.h"

namespace tstn::network {

double generator_forward_flops(const NetworkOptions& o, std::int64_t batch) {
  const double B = static_cast<double>(batch), T = o.window, N = o.num_vertices, W = o.width;
  const double rows = B * T * N;
  double macs = rows * (3.0 * 64 + 64.0 * 128 + 128.0 * W);  // E_s
  if (o.temporal == Temporal::kGlobal) {
    const double H = o.global_hidden, L = o.lstm_hidden;
    macs += B * T * (3.0 * N * H + L * 3.0 * N);
    macs += B * T * 4.0 * L * ((H + L) + (o.lstm_layers - 1) * (L + L));
  } else if (o.temporal == Temporal::kPointwise) {
    const double P = o.pointwise_hidden;
    macs += rows * (W * P + 4.0 * P * (P + P) + P * 3.0);
  }
  const double C = o.decoder_channels(), C2 = static_cast<double>(o.decoder_channels() / 2),
               C4 = static_cast<double>(o.decoder_channels() / 4);
  auto block = [](double c) { return 3.0 * c * c + 3.0 * 2.0 * 3.0 * c; };  // three fc, three AdaIN
  macs += rows * (C * C + block(C) + C * C2 + block(C2) + C2 * C4 + block(C4) + C4 * 3.0);
  return 2.0 * macs;
}

double discriminator_forward_flops(const NetworkOptions& o, std::int64_t frames) {
  const double f = static_cast<double>(frames);
  if (o.pooled_discriminator) return 2.0 * f * (o.num_vertices * (3.0 * 64 + 64.0 * 128) + 128.0);
  return 2.0 * f * (3.0 * o.num_vertices * 512 + 512.0 * 128 + 128.0);
}

}  // namespace tstn::network
