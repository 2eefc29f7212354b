"""The Qt widgets: they display the model's state and forward input to it, and never reach the
store or the face (those come through the model's ports)."""
