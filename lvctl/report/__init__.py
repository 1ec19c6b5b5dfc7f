"""Reports: files written from results (tables and figures). A leaf: may import plot."""
