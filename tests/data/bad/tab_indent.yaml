# tests/data/bad/tab_indent.yaml: a tab in the indentation
# expect: 2 "invalid yaml"
stages:
	surface:
		run: read_mesh
