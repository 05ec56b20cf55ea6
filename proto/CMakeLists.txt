# proto/: the wire API (package motiongraph.v1). Filled in by the server issue.
