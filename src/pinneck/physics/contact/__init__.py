"""Head contacts: head restraint, seatback and airbag surfaces (scenario ``[contacts]``).

* :mod:`.characteristic`: force against penetration, hysteresis, damping, friction;
* :mod:`.geometry`: the head's contact spheres (URDF ``<collision>``) and rounded boxes;
* :mod:`.setup`: surfaces, their carrier (sled or seat), the rotating seatback;
* :mod:`.system`: the forces in the equations of motion, the state, the Jacobian, channels;
* :mod:`.config`: the scenario keys (``docs/scenario.md``).
"""

from pinneck.physics.contact.characteristic import Characteristic
from pinneck.physics.contact.setup import ContactSetup, Seat, Surface
from pinneck.physics.contact.system import ContactModel

__all__ = ["Characteristic", "ContactModel", "ContactSetup", "Seat", "Surface"]
