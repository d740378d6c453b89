"""A brain file that does not parse."""
class Broken:
    def step(self, frame)
        return None
