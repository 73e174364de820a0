# Helpers of the Godot checks (tests/godot/*.gd), preloaded by each.
extends Reference


# The first node of class type at or below node, or null.
static func find(node, type):
	if node.is_class(type):
		return node
	for child in node.get_children():
		var found = find(child, type)
		if found != null:
			return found
	return null


static func read_json(path):
	var f = File.new()
	f.open(path, File.READ)
	var parsed = JSON.parse(f.get_as_text()).result
	f.close()
	return parsed


static func write_json(path, value):
	var f = File.new()
	f.open(path, File.WRITE)
	f.store_string(JSON.print(value))
	f.close()
