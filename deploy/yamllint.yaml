# yamllint settings for everything under deploy/ (tests/deploy runs
# `yamllint -s -c deploy/yamllint.yaml deploy/`): yamllint's defaults, with lines up to 100
# characters like the rest of the repository and every document opened with "---".
---
extends: default
rules:
  line-length:
    max: 100
  document-start:
    present: true
  comments:
    min-spaces-from-content: 1
