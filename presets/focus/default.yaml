effect: focus
version: 1
description: The chain's defaults (talk kernel, 85 mm f/2), focus on the first mannequin's row
values: {}
