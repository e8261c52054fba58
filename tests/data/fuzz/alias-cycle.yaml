name: &n [*n]
