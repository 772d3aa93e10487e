name: glow
description: A soft glow around a point
passes:
  - name: main
    fragment: glow.frag
