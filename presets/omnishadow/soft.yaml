effect: omnishadow
version: 1
description: The talk's soft shadow only - the character drawn into a cube's alpha from the light and blurred
values:
  lightPos: [1.3, 1.0, 0.9]
  method: 2
