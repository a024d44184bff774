# node: see below
