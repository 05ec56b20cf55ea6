// `motiongraph sweep` (being written).
