effect: lookdev
version: 1
description: Terracotta ball with a cool rim
values:
  baseColor: [0.80, 0.32, 0.18]
  specExponent: 64.0
  rimBias: 0.05
  viewMode: Lit
