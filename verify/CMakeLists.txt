# verify: the derivation checker (issue 3)
